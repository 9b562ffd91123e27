// The station against a board in QEMU, driven from the page in a real browser:
// the board's link UART (UART1) on TCP, its console (UART0) in a file that the
// station follows for the telemetry (--board-tlm). Checks, from the board's
// own TLM lines:
//  1. the page connects and the board's telemetry reaches it;
//  2. acknowledged, dead-man and reach held: the board's link is ok and its
//     machine moves out (and return frames come back over TCP);
//  3. the driving page closed: the board's link times out and it holds the
//     machine in the safe state (seen from a page that only observes).
// usage: node board.test.mjs BOARD FW.elf TABLES MACHINE_ID_FILE SCENARIO SIM STATION OUT_DIR
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import { Child, assert, launchBrowser, waitInPage, run, sleep } from './harness.mjs';

const [board, elf, tables, idFile, scenario, sim, stationBin, out] = process.argv.slice(2);
const machineId = fs.readFileSync(idFile, 'utf8').trim();

const canRaise = spawnSync('nice', ['-n', '-5', 'true']).status === 0;
const QEMU_NICE = canRaise ? -5 : 0, BROWSER_NICE = 10;

// Chromium at a lower priority than QEMU (its start and the page's WebGL take a core).
function nicedChromium() {
  const wrapper = path.join(out, 'chromium-niced.sh');
  fs.writeFileSync(wrapper, `#!/bin/sh\nexec nice -n ${BROWSER_NICE} "${process.env.CHROMIUM || '/usr/bin/chromium'}" "$@"\n`,
    { mode: 0o755 });
  process.env.CHROMIUM = wrapper;
}

async function freeTcpPort() {
  const server = net.createServer();
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const { port } = server.address();
  await new Promise((resolve) => server.close(resolve));
  return port;
}

// The firmware with the test tables and the live run script in its flash slots.
function boardImage() {
  const script = path.join(out, 'live.run'), image = path.join(out, 'fw.elf');
  execFileSync(sim, ['compile', '--scenario', scenario, '--machine-id', machineId, '-o', script]);
  execFileSync('arm-none-eabi-objcopy', [`--update-section=.table_image=${tables}`,
    `--update-section=.run_script=${script}`, elf, image]);
  return image;
}

// QEMU as tools/dev qemu --live starts it, but UART0 to a file. Instructions
// are counted (-icount shift=0,sleep=on): host load cannot make the board
// overrun its cycle, but its idle time passes in real time, so a QEMU kept
// off the CPU for 8 periods ends in the watchdog. QEMU mostly sleeps: it runs
// before the browser (niced, BROWSER_NICE) where the system allows it.
async function startBoard(image, consoleFile, cleanup) {
  for (let attempt = 0; attempt < 8; ++attempt) {
    const port = await freeTcpPort();
    fs.rmSync(consoleFile, { force: true });
    const qemu = new Child('qemu', 'nice', ['-n', String(QEMU_NICE), 'qemu-system-arm', '-M', board, '-nographic', '-monitor', 'none',
      '-semihosting-config', 'enable=on,target=native', '-kernel', image, '-serial', `file:${consoleFile}`,
      '-serial', `tcp:127.0.0.1:${port},server=on,wait=off,nodelay=on`, '-icount', 'shift=0,sleep=on']);
    cleanup.push(() => qemu.kill('SIGKILL'));
    for (let i = 0; i < 100 && !fs.existsSync(consoleFile) && qemu.proc.exitCode === null; ++i) await sleep(100);
    await sleep(300);
    if (qemu.proc.exitCode === null) return { qemu, port };
    console.log(`   qemu ended at once (port ${port} taken?): ${qemu.output.trim()}`);
  }
  throw new Error('QEMU did not start on any of 8 free ports');
}

// Clears a latched fault the way an operator does: keys released, acknowledge at neutral.
async function acknowledge(page, held) {
  for (const k of held) await page.keyboard.up(k);
  await page.keyboard.down('Enter');
  await waitInPage(page, () => window.station.lastSample && window.station.lastSample.fault === 'none' &&
    window.station.lastSample.status === 'running', null, 'the board to run after the acknowledgement');
  await page.keyboard.up('Enter');
  for (const k of held) await page.keyboard.down(k);
}

// The TLM lines the board wrote to its console file.
function consoleTlmCount(consoleFile) {
  return fs.readFileSync(consoleFile, 'utf8').split('\n').filter((l) => l.startsWith('TLM ')).length;
}

async function driveTheBoard(page) {
  await acknowledge(page, []);
  const start = await page.evaluate(() => window.station.lastSample.teeth);
  await page.keyboard.down('Space');
  await page.keyboard.down('KeyW');
  const deadline = Date.now() + 120000;
  for (;;) {
    const s = await page.evaluate(() => window.station.lastSample);
    const d = Math.hypot(s.teeth[0] - start[0], s.teeth[1] - start[1], s.teeth[2] - start[2]);
    if (s.ls === 'ok' && s.cmd[0] > 0 && d > 0.1) {
      assert.ok(s.teeth[0] > start[0], `reach out moved the board's teeth outwards (x ${start[0]} -> ${s.teeth[0]})`);
      console.log(`   the board's teeth moved ${d.toFixed(3)} m, cycle ${s.cycle}, link ${s.ls}`);
      return;
    }
    if (s.fault !== 'none') {
      console.log(`   (fault ${s.fault} latched on the board: acknowledging)`);
      await acknowledge(page, ['Space', 'KeyW']);
    }
    if (Date.now() > deadline) throw new Error(`timed out waiting for the board to move: ${JSON.stringify(s)}`);
    await sleep(50);
  }
}

// One run against a fresh board; throws if the board ends before the checks do.
async function runOnce(image, consoleFile, cleanup) {
  const { qemu, port } = await startBoard(image, consoleFile, cleanup);
  const ended = qemu.exited.then(({ code }) => { throw new Error(`the board's run ended (QEMU exit ${code})`); });
  ended.catch(() => {});
  const checks = checkTheBoard(qemu, port, consoleFile, cleanup);
  checks.catch(() => {});
  await Promise.race([checks, ended]);
}

async function checkTheBoard(qemu, port, consoleFile, cleanup) {
  const station = new Child('stickslip-station', stationBin, ['--tables', tables, '--tcp', `127.0.0.1:${port}`,
    '--board-tlm', consoleFile, '--telemetry-port', '0', '--http-port', '0']);
  cleanup.push(() => station.kill('SIGKILL'));
  const url = `http://127.0.0.1:${(await station.waitFor(/page at http:\/\/127\.0\.0\.1:(\d+)\//))[1]}/`;
  const browser = await launchBrowser();
  cleanup.push(() => browser.close());
  const page = await browser.newPage();
  page.on('pageerror', (e) => console.log(`page error: ${e}`));
  await page.goto(url);
  await page.bringToFront();
  console.log('1. the page connects and shows the board\'s telemetry');
  await waitInPage(page, () => window.station.ready && window.station.live.connected && window.station.lastSample,
    null, 'the page to connect and a first moment from the board');
  console.log('2. the dead-man and reach held: the board\'s link is ok and its machine moves');
  await driveTheBoard(page);
  const status = await page.evaluate(() => window.station.status);
  assert.ok(status.returns > 0 && status.ret && status.ret.ls === 'ok',
    `return frames come back from the board over TCP: ${JSON.stringify({ returns: status.returns, ret: status.ret })}`);
  assert.ok(status.returns_refused <= 1, `at most the first return frame is cut: ${status.returns_refused} refused`);
  console.log(`   ${status.frames_sent} frames sent, ${status.returns} return frames, ${status.telemetry} TLM lines`);
  console.log('3. the page closed: the board\'s link times out and it holds the machine');
  const observer = await browser.newPage();
  await observer.goto(`${url}?observe`);
  await waitInPage(observer, () => window.station.ready && window.station.lastSample, null, 'the observer page');
  await page.close();
  const stopped = await waitInPage(observer, () => window.station.lastSample.ls === 'timed_out' &&
    window.station.status && !window.station.status.sending && window.station.lastSample, null,
  'the board\'s link to time out after the page closed');
  assert.equal(stopped.status, 'safe_state', 'the board holds the machine in the safe state');
  assert.equal(stopped.fault, 'link_timeout', 'the board latched link_timeout');
  const lines = consoleTlmCount(consoleFile);
  assert.ok(lines > 100, `the board's console holds its TLM lines (${lines})`);
  assert.equal(qemu.proc.exitCode, null, 'the board still runs (its run is longer than the test)');
}

// Idle time passes in real time, so a host that stalls QEMU for more than the
// watchdog's 8 periods ends the run (NMI): the host's fault, not the board's
// (as host_tests/firmware/check_live_link.sh). Such a run is run again, at
// most twice; any other failure fails the test.
run(async (cleanup) => {
  fs.mkdirSync(out, { recursive: true });
  const consoleFile = path.join(out, 'console.log'), image = boardImage();
  nicedChromium();
  for (let attempt = 1; ; ++attempt) {
    const local = [];
    try {
      await runOnce(image, consoleFile, local);
      return;
    } catch (e) {
      const log = fs.existsSync(consoleFile) ? fs.readFileSync(consoleFile, 'utf8') : '';
      const stalled = /^FAULT watchdog: /m.test(log) || /^RUN END .* overruns=[1-9]/m.test(log);
      if (!stalled || attempt === 3) throw e;
      console.log(`   the host stalled QEMU (${log.match(/^(FAULT watchdog|RUN END).*$/m)[0]}): run ${attempt + 1}`);
    } finally {
      for (const c of local.reverse()) {
        try { await c(); } catch { /* already gone */ }
      }
    }
  }
});
