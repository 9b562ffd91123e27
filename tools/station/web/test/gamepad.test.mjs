// The live station driven by a gamepad (Gamepad API), in a real browser,
// against the live simulator. The browser has no gamepad, so one is made
// before the page loads: navigator.getGamepads returns a standard-mapping
// pad whose axes and buttons the test sets, and "gamepadconnected" is sent.
//  1. the pad's acknowledge button clears the start-up fault;
//  2. the dead-man button held and the left stick up move the machine out (reach);
//  3. releasing the dead-man stops it (stick still deflected);
//  4. with reach and curl swapped in the page's mapping, the same stick curls
//     and reach stays at 0;
// and all along the page is brought back to the front when it lost the focus
// (without it, it sends no input: the machine's link times out).
// usage: node gamepad.test.mjs SIM STATION TABLES MACHINE_ID_FILE SCENARIO OUT_DIR
import fs from 'node:fs';
import path from 'node:path';
import {
  Child, GENEROUS_MS, assert, faultFreeSecond, freeUdpPort, launchBrowser, modelFocus, toFront, waitInPage, run, sleep,
} from './harness.mjs';

const [sim, stationBin, tables, idFile, scenario, out] = process.argv.slice(2);
const machineId = fs.readFileSync(idFile, 'utf8').trim();
const DEADMAN = 4, ACK = 0;  // the default mapping's buttons (input.js): left bumper, A
const LEFT_Y = 1;            // the default reach axis: up is -1
const STICK = 0.6;           // the stick's deflection: the keyboard's, which the live test drives with

// Runs in the page before its scripts: the fake pad, at window.fakePad.
function installFakeGamepad() {
  const pad = {
    id: 'stickslip test pad (STANDARD GAMEPAD)',
    index: 0,
    connected: true,
    mapping: 'standard',
    timestamp: 0,
    axes: [0, 0, 0, 0],
    buttons: Array.from({ length: 17 }, () => ({ pressed: false, touched: false, value: 0 })),
  };
  window.fakePad = pad;
  Object.defineProperty(Navigator.prototype, 'getGamepads', {
    configurable: true,
    value: () => [pad, null, null, null],
  });
  window.addEventListener('DOMContentLoaded', () => {
    const e = new Event('gamepadconnected');
    e.gamepad = pad;
    window.dispatchEvent(e);
  });
}

// Sets the pad's axes (index -> value) and buttons (index -> pressed).
async function setPad(page, { axes = {}, buttons = {} }) {
  await page.evaluate((a, b) => {
    const pad = window.fakePad;
    for (const [i, v] of Object.entries(a)) pad.axes[Number(i)] = v;
    for (const [i, p] of Object.entries(b)) pad.buttons[Number(i)] = { pressed: p, touched: p, value: p ? 1 : 0 };
    pad.timestamp = performance.now();
  }, axes, buttons);
}

// Clears a latched fault with the pad: everything released, acknowledge at neutral,
// then the previous axes and buttons again. (A loaded machine can overrun a cycle of
// the sanitized simulator: that latches cycle_overrun.) The page sends only with the focus.
async function acknowledge(page) {
  await toFront(page);
  const before = await page.evaluate(() => ({ axes: [...window.fakePad.axes],
    buttons: window.fakePad.buttons.map((b) => b.pressed) }));
  await setPad(page, { axes: { 0: 0, 1: 0, 2: 0, 3: 0 }, buttons: { [DEADMAN]: false } });
  await setPad(page, { buttons: { [ACK]: true } });
  await waitInPage(page, () => window.station.lastSample.fault === 'none' &&
    window.station.lastSample.status === 'running', null, 'the acknowledged machine to run');
  await setPad(page, { buttons: { [ACK]: false } });
  await setPad(page, { axes: { ...before.axes }, buttons: { [DEADMAN]: before.buttons[DEADMAN] } });
}

// Waits for fn(sample, arg) in the page, acknowledging any fault that latches
// meanwhile, and bringing the page back to the front when it lost the focus.
async function driveUntil(page, fn, arg, what) {
  const deadline = Date.now() + GENEROUS_MS;
  for (;;) {
    const r = await page.evaluate((f, a) => {
      const s = window.station.lastSample;
      return { done: new Function('s', 'a', `return (${f})(s, a)`)(s, a), fault: s.fault, s,
        status: window.station.status, pad: window.fakePad, focused: window.station.live.focused() };
    }, fn.toString(), arg);
    if (r.done) return r.s;
    if (r.fault !== 'none') {
      console.log(`   (fault ${r.fault} latched: acknowledging)`);
      await acknowledge(page);
    } else if (!r.focused) {
      console.log('   (the page lost the focus: bringing it to the front)');
      await toFront(page);
    }
    if (Date.now() > deadline) {
      const { cmd, teeth, status, ls, mode } = r.s, { command, deadman, sending } = r.status || {};
      throw new Error(`timed out waiting for ${what}: last moment ${JSON.stringify({ cmd, teeth, status, ls, mode })}, arg ${JSON.stringify(arg)}, ` +
        `station ${JSON.stringify({ command, deadman, sending })}, pad axes ${JSON.stringify(r.pad.axes)}`);
    }
    await sleep(50);
  }
}

const moved = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

async function startAll(cleanup) {
  fs.mkdirSync(out, { recursive: true });
  const telemetryPort = await freeUdpPort();
  const simulator = new Child('stickslip-sim', sim, ['run', '--live', '--port', '0', '--telemetry-port',
    String(telemetryPort), '--duration-s', '600', '--tables', tables, '--machine-id', machineId, '--scenario', scenario,
    '--out', path.join(out, 'sim'), '--quiet']);
  cleanup.push(() => simulator.kill('SIGKILL'));
  const simPort = (await simulator.waitFor(/UDP 127\.0\.0\.1:(\d+)/))[1];
  const station = new Child('stickslip-station', stationBin, ['--tables', tables, '--udp', `127.0.0.1:${simPort}`,
    '--telemetry-port', String(telemetryPort), '--http-port', '0']);
  cleanup.push(() => station.kill('SIGKILL'));
  const url = `http://127.0.0.1:${(await station.waitFor(/page at http:\/\/127\.0\.0\.1:(\d+)\//))[1]}/`;
  const browser = await launchBrowser();
  cleanup.push(() => browser.close());
  const page = await browser.newPage();
  page.on('console', (m) => console.log(`page: ${m.text()}`));
  page.on('pageerror', (e) => console.log(`page error: ${e}`));
  await page.evaluateOnNewDocument(installFakeGamepad);
  await page.evaluateOnNewDocument(modelFocus);
  await page.goto(url);
  await toFront(page);
  return { page };
}

async function deadManAndStickMove(page) {
  const start = await page.evaluate(() => window.station.lastSample.teeth);
  await setPad(page, { axes: { [LEFT_Y]: -STICK }, buttons: { [DEADMAN]: true } });
  const s = await driveUntil(page, (t, a) => t.cmd[0] > 0 &&
    Math.hypot(t.teeth[0] - a[0], t.teeth[1] - a[1], t.teeth[2] - a[2]) > 0.15, start,
  'the teeth to move 15 cm with the stick up and the dead-man held');
  assert.ok(s.teeth[0] > start[0], `reach out moved the teeth outwards (x ${start[0]} -> ${s.teeth[0]})`);
  assert.ok(Math.abs(s.cmd[3]) < 1e-9, `only reach was commanded, curl is ${s.cmd[3]}`);
  const status = await page.evaluate(() => window.station.status);
  assert.ok(status.deadman && status.command[0] === STICK * 1000, `the station got the pad's dead-man and reach: ` +
    `${JSON.stringify({ deadman: status.deadman, command: status.command })}`);
}

async function releasedDeadManStops(page) {
  await setPad(page, { buttons: { [DEADMAN]: false } });
  await waitInPage(page, () => window.station.lastSample.cmd.every((v) => v === 0), null, 'a neutral command');
  // Stopped by the released dead-man, with the stick deflected, not by a fault: a
  // window in which the page lost the focus (and sent nothing) is tried again.
  const { held, after } = await faultFreeSecond(page, {
    held: 'the stick deflected',
    mark: () => padHeld(page),
    lost: async (before) => {
      const now = await padHeld(page);
      // The page read the stick at both ends, and kept the focus between them.
      for (const [end, p] of [['start', before], ['end', now]]) {
        if (!p.focused) return `no focus at the ${end}`;
        if (p.reach !== STICK || p.deadman) return `reach ${p.reach}, dead-man ${p.deadman} read at the ${end}`;
      }
      return now.losses === before.losses ? null : 'the page lost the focus';
    },
    acknowledge: () => acknowledge(page),
    holdAgain: () => toFront(page),
  });
  const d = moved(held.teeth, after.s.teeth);
  assert.ok(d < 0.002, `the machine stopped: moved ${d} m in 1 s`);
  assert.ok(after.s.cmd.every((v) => v === 0), 'the command stayed neutral with the stick deflected');
  assert.ok(after.status.sending && !after.status.deadman, 'the station sends neutral frames, dead-man released');
}

// What the page reads from the pad, whether it has the focus to send it, and how often it lost it.
const padHeld = (page) => page.evaluate(() => {
  const i = window.station.live.input.read();
  return { reach: i.axes[0], deadman: i.deadman, focused: window.station.live.focused(), losses: window.focusLosses };
});

// The operator's mapping panel: reach on the right stick's x (2), curl on the left stick's y (1).
async function swappedMappingCurls(page) {
  const saved = await page.evaluate(() => {
    const m = JSON.parse(document.getElementById('mapping').value);
    [m.axes.reach.gamepad_axis, m.axes.curl.gamepad_axis] = [m.axes.curl.gamepad_axis, m.axes.reach.gamepad_axis];
    document.getElementById('mapping').value = JSON.stringify(m);
    document.getElementById('mapping-save').click();
    return document.getElementById('mapping-error').textContent;
  });
  assert.equal(saved, 'saved', 'the swapped mapping was accepted');
  await toFront(page);
  const start = await page.evaluate(() => window.station.lastSample.q);
  await setPad(page, { axes: { [LEFT_Y]: -0.8 }, buttons: { [DEADMAN]: true } });
  const s = await driveUntil(page, (t, q0) => t.cmd[3] !== 0 && Math.abs(t.q[3] - q0[3]) > 5, start,
    'the bucket to curl 5 degrees with the stick up');
  assert.ok(Math.abs(s.cmd[0]) < 1e-9, `the left stick no longer reaches: reach is ${s.cmd[0]}`);
  const status = await page.evaluate(() => window.station.status);
  assert.ok(status.command[0] === 0 && status.command[3] !== 0,
    `the station's command is curl only: ${JSON.stringify(status.command)}`);
  // The left stick up is -0.8 and curl is not inverted: the curl command is negative.
  assert.ok(status.command[3] < 0, `curl follows the axis's sign: ${status.command[3]}`);
  await setPad(page, { axes: { [LEFT_Y]: 0, 2: 0.8 } });
  await driveUntil(page, (t) => t.cmd[0] !== 0 && t.cmd[3] === 0, null, 'the right stick to reach');
  await setPad(page, { axes: { 2: 0 }, buttons: { [DEADMAN]: false } });
}

run(async (cleanup) => {
  const { page } = await startAll(cleanup);
  await waitInPage(page, () => window.station.ready && window.station.live.connected && window.station.lastSample,
    null, 'the page to connect and a first moment');
  const pads = await page.evaluate(() => navigator.getGamepads().filter((g) => g).map((g) => g.id));
  assert.deepEqual(pads, ['stickslip test pad (STANDARD GAMEPAD)'], 'the page sees the fake pad');
  console.log('1. the pad\'s acknowledge button starts the machine');
  await acknowledge(page);
  console.log('2. the dead-man button and the left stick move the machine out');
  await deadManAndStickMove(page);
  console.log('3. releasing the dead-man stops it (stick still deflected)');
  await releasedDeadManStops(page);
  console.log('4. reach and curl swapped in the mapping: the left stick curls');
  await swappedMappingCurls(page);
});
