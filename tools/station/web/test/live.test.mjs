// The live station in a real browser, against the live simulator:
//  1. the page loads and connects (the telemetry reaches the view);
//  2. a screenshot's pixels show the spheres where the telemetry puts them;
//  3. keys held with the dead-man move the machine (seen in the telemetry);
//  4. releasing the dead-man stops it;
//  5. closing the page stops the commands, and the link timeout the machine
//     (seen from a second page that only observes);
//  6. killing the station stops the machine within the link timeout plus one
//     cycle (the simulator's log.csv: last good frame to link_timeout);
// and all along, the driving page holds just the keys pressed since it last
// had the focus (it forgets them when it loses it: they are pressed again).
// usage: node live.test.mjs SIM STATION TABLES MACHINE_ID_FILE SCENARIO OUT_DIR
import fs from 'node:fs';
import path from 'node:path';
import {
  Child, GENEROUS_MS, assert, faultFreeSecond, freeUdpPort, launchBrowser, modelFocus, toFront, waitInPage, readCsv,
  run, sleep, pixelsAt,
} from './harness.mjs';

const [sim, stationBin, tables, idFile, scenario, out] = process.argv.slice(2);
const machineId = fs.readFileSync(idFile, 'utf8').trim();
const TIMEOUT_MS = 500, PERIOD_MS = 50;  // the scenario's link timeout and period (station_live_scenario.json)

const hueOf = ([r, g, b]) => {
  const max = Math.max(r, g, b), min = Math.min(r, g, b), d = max - min;
  if (d === 0) return { h: 0, s: 0 };
  const h = max === r ? ((g - b) / d + 6) % 6 : max === g ? (b - r) / d + 2 : (r - g) / d + 4;
  return { h: h * 60, s: d / max };
};
const hueDistance = (a, b) => Math.min(Math.abs(a - b), 360 - Math.abs(a - b));

// The world centre of sphere i of link l by the moment's own transform (not the view's).
function worldCentre(sample, model, l, i) {
  const [x, y, z] = model.links[l].spheres[i];
  const t = sample.L[l];
  return [0, 1, 2].map((r) => t[4 * r] * x + t[4 * r + 1] * y + t[4 * r + 2] * z + t[4 * r + 3]);
}

// A sphere of link l whose centre no sphere of another link hides from the camera.
function visibleSphere(sample, model, l, eye) {
  const sub = (a, b) => a.map((v, i) => v - b[i]);
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const others = [];
  model.links.forEach((link, m) => {
    if (m !== l) link.spheres.forEach((s, i) => others.push([worldCentre(sample, model, m, i), s[3]]));
  });
  const order = model.links[l].spheres.map((s, i) => i).sort((a, b) => model.links[l].spheres[b][3] - model.links[l].spheres[a][3]);
  for (const i of order) {
    const c = worldCentre(sample, model, l, i), radius = model.links[l].spheres[i][3];
    const d = sub(c, eye), len = Math.sqrt(dot(d, d)), dir = d.map((v) => v / len);
    // Hidden when another link's sphere meets the ray to the centre before this sphere's surface does.
    const hidden = others.some(([o, r]) => {
      const v = sub(o, eye), t = dot(v, dir), off2 = dot(v, v) - t * t, big = (r * 1.1) ** 2;
      return off2 < big && t - Math.sqrt(big - off2) < len - radius + 0.05;
    });
    if (!hidden) return c;
  }
  return null;
}

async function checkSpheresInScreenshot(page) {
  const { sample, model, colours, background, eye } = await page.evaluate(() => ({
    sample: window.station.lastSample,
    model: window.station.config.model,
    colours: window.station.view.links.map((l) => l.material.color.getHexString()),
    background: window.station.view.scene.background.getHexString(),
    eye: window.station.view.camera.position.toArray(),
  }));
  const png = await page.screenshot({ encoding: 'base64' });
  fs.writeFileSync(path.join(out, 'live.png'), Buffer.from(png, 'base64'));
  const probes = [];
  for (const l of [1, 2, 3, 4]) {  // house, boom, stick, bucket
    const c = visibleSphere(sample, model, l, eye);
    if (!c) continue;
    const p = await page.evaluate((w) => window.station.view.project(w[0], w[1], w[2]), c);
    probes.push({ l, p });
  }
  assert.ok(probes.length >= 3, 'at least three links have a sphere in view');
  const pixels = await pixelsAt(page, png, [...probes.map(({ p }) => [p.x, p.y]), [30, 60]]);
  const hex = (s) => [0, 2, 4].map((i) => parseInt(s.slice(i, i + 2), 16));
  probes.forEach(({ l, p }, k) => {
    const want = hueOf(hex(colours[l])), got = hueOf(pixels[k]);
    assert.ok(got.s > 0.25 && hueDistance(want.h, got.h) < 25,
      `link ${l}: the pixel at (${p.x.toFixed(0)}, ${p.y.toFixed(0)}) where the telemetry puts its sphere is ` +
      `rgb(${pixels[k]}), not the link's colour #${colours[l]}`);
  });
  const bg = pixels[pixels.length - 1], want = hex(background);
  assert.ok(bg.every((v, i) => Math.abs(v - want[i]) < 40), `a pixel far from the machine is rgb(${bg}), not the background`);
  console.log(`   ${probes.length} links found at their telemetry positions`);
}

// The keys the page holds and those the model (harness.mjs, modelFocus) says it should.
const heldKeys = (page) => page.evaluate(() => ({
  page: [...window.station.live.input.keys].sort(), model: [...window.modelKeys].sort() }));

// Presses keys afresh (up then down: a press, not a repeat) and waits for the page to hold them.
async function press(page, keys) {
  for (const k of keys) {
    await page.keyboard.up(k);
    await page.keyboard.down(k);
  }
  await waitInPage(page, (ks) => ks.every((k) => window.station.live.input.keys.has(k)), keys,
    `the page to hold ${keys.join(', ')}`);
}

// Clears a latched fault the way an operator does: keys released, acknowledge at neutral.
// (A loaded machine can overrun a cycle of the sanitized simulator: that latches cycle_overrun.)
async function acknowledge(page, held) {
  await toFront(page);
  for (const k of held) await page.keyboard.up(k);
  await page.keyboard.down('Enter');
  await waitInPage(page, () => window.station.lastSample.fault === 'none' &&
    window.station.lastSample.status === 'running', null, 'the acknowledged machine to run');
  await page.keyboard.up('Enter');
  await press(page, held);
}

// Waits for fn(sample, arg) in the page with the keys held, acknowledging any
// fault that latches meanwhile, and pressing again the keys the page forgot
// when it lost the focus. The page must hold exactly the keys of the model.
async function driveUntil(page, fn, arg, held, what) {
  const deadline = Date.now() + GENEROUS_MS;
  for (;;) {
    const r = await page.evaluate((f, a) => {
      const s = window.station.lastSample;
      return { done: new Function('s', 'a', `return (${f})(s, a)`)(s, a), fault: s.fault, s,
        keys: [...window.station.live.input.keys].sort(), model: [...window.modelKeys].sort() };
    }, fn.toString(), arg);
    assert.deepEqual(r.keys, r.model, 'the page holds the keys pressed since it last had the focus, no more, no fewer');
    if (r.done) return r.s;
    const forgotten = held.filter((k) => !r.keys.includes(k));
    if (r.fault !== 'none') {
      console.log(`   (fault ${r.fault} latched: acknowledging)`);
      await acknowledge(page, held);
    } else if (forgotten.length > 0) {
      console.log(`   (the page lost the focus and forgot ${forgotten.join(', ')}: pressing again)`);
      await toFront(page);
      await press(page, held);
    }
    if (Date.now() > deadline) throw new Error(`timed out waiting for ${what}`);
    await sleep(50);
  }
}

const moved = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

// The simulator, the station and the browser's driving page.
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
  const page = await openDrivingPage(browser, url);
  return { simulator, station, browser, page, url };
}

// A page that drives, in front with the focus, with the model of its held keys.
async function openDrivingPage(browser, url) {
  const page = await browser.newPage();
  page.on('console', (m) => console.log(`page: ${m.text()}`));
  page.on('pageerror', (e) => console.log(`page error: ${e}`));
  await page.evaluateOnNewDocument(modelFocus);
  await page.goto(url);
  await toFront(page);
  return page;
}

async function deadManMoves(page) {
  const start = await page.evaluate(() => window.station.lastSample.teeth);
  await press(page, ['Space', 'KeyW']);
  const movedTo = (await driveUntil(page, (t, s) =>
    t.cmd[0] > 0 && Math.hypot(t.teeth[0] - s[0], t.teeth[1] - s[1], t.teeth[2] - s[2]) > 0.15,
  start, ['Space', 'KeyW'], 'the teeth to move 15 cm with reach held')).teeth;
  assert.ok(movedTo[0] > start[0], `reach out moved the teeth outwards (x ${start[0]} -> ${movedTo[0]})`);
}

async function releasedDeadManStops(page) {
  await page.keyboard.up('Space');
  await waitInPage(page, () => window.station.lastSample.cmd.every((v) => v === 0), null, 'a neutral command');
  // Stopped by the released dead-man, with reach held, not by a fault: a window
  // in which the page lost the focus (and forgot reach) is tried again.
  const { held, after } = await faultFreeSecond(page, {
    held: 'reach held',
    lost: async () => {
      const keys = await heldKeys(page);
      assert.deepEqual(keys.page, keys.model, 'the page holds the keys pressed since it last had the focus');
      // The model forgets reach at any loss of the focus: still in it, reach was held all the window.
      return keys.page.includes('KeyW') ? null : 'reach forgotten';
    },
    acknowledge: () => acknowledge(page, ['KeyW']),
    holdAgain: async () => {
      await toFront(page);
      await press(page, ['KeyW']);
    },
  });
  const d = moved(held.teeth, after.s.teeth);
  assert.ok(d < 0.002, `the machine stopped: moved ${d} m in 1 s`);
  assert.ok(after.s.cmd.every((v) => v === 0), 'the command stayed neutral with reach held');
  assert.ok(after.status.sending, 'the station still sends (neutral) frames: the link stays up');
}

// Returns the new driving page.
async function closingThePageStops(browser, page, url) {
  const observer = await browser.newPage();
  await observer.goto(`${url}?observe`);
  await waitInPage(observer, () => window.station.ready && window.station.lastSample, null, 'the observer page');
  // The browser gives the new page the focus: the driving page, behind, forgot its keys.
  const behind = await heldKeys(page);
  assert.deepEqual(behind.page, behind.model, 'the page behind the observer holds only the keys it should');
  console.log(`   behind the observer the driving page holds [${behind.page}] (it held KeyW before)`);
  await toFront(page);
  await press(page, ['Space', 'KeyW']);
  await driveUntil(page, (t) => t.cmd[0] > 0, null, ['Space', 'KeyW'], 'reach commanded again');
  await page.close();
  const stopped = await waitInPage(observer, () => window.station.lastSample.ls === 'timed_out' &&
    window.station.status && !window.station.status.sending && window.station.lastSample, null,
  'the link to time out after the page closed');
  assert.equal(stopped.status, 'safe_state', 'the timed-out link holds the machine in the safe state');
  const next = await openDrivingPage(browser, url);
  await waitInPage(next, () => window.station.ready && window.station.live.connected && window.station.lastSample,
    null, 'a new driving page');
  await acknowledge(next, ['KeyW']);
  return next;
}

async function killingTheStationStops(page, station, simulator) {
  await press(page, ['Space']);
  await driveUntil(page, (t) => t.cmd[0] > 0, null, ['Space', 'KeyW'], 'reach commanded again');
  await sleep(300);
  station.kill('SIGKILL');
  await station.exited;
  await waitInPage(page, () => !window.station.live.connected, null, 'the page to see the station gone');
  await sleep(1000);
  simulator.kill('SIGINT');
  const end = await simulator.exited;
  assert.equal(end.code, 0, `the simulator ended cleanly:\n${simulator.output}`);
  const rows = readCsv(path.join(out, 'sim', 'log.csv'));
  let lastGood = -1;
  rows.forEach((r, i) => { if (i > 0 && Number(r.link_good) > Number(rows[i - 1].link_good)) lastGood = i; });
  assert.ok(lastGood > 0, 'good frames arrived');
  assert.ok(Number(rows[lastGood].cmd_reach) > 0, 'the machine was commanded to move when the frames stopped');
  // The state, not the fault's name: a fault latched just before (an overrun) keeps its name.
  const timedOut = rows.findIndex((r, i) => i > lastGood && r.link_state === 'timed_out');
  assert.ok(timedOut > lastGood, 'the link timed out after the last good frame');
  // The controller looks at the link once a cycle: it must stop at the first cycle past the timeout, one
  // period after the last within it. On a loaded machine that cycle can start late (the simulator was off
  // the CPU; a cycle over 1.5 periods late latches cycle_overrun): the bound is then that cycle's own length.
  // (The log's times are whole ms: rounded, the difference is exact.)
  const msAfterGood = (i) => Math.round((Number(rows[i].time_s) - Number(rows[lastGood].time_s)) * 1000);
  for (let i = lastGood + 1; i < timedOut; ++i) {
    assert.ok(msAfterGood(i) < TIMEOUT_MS, `cycle ${rows[i].cycle}, ${msAfterGood(i)} ms after the last good ` +
      `frame, past the timeout, still ran with the link ${rows[i].link_state}`);
  }
  const ms = msAfterGood(timedOut), lastCycleMs = ms - msAfterGood(timedOut - 1);
  assert.ok(ms <= TIMEOUT_MS + Math.max(PERIOD_MS, lastCycleMs),
    `safe state ${ms} ms after the last good frame (its cycle ${lastCycleMs} ms after the one before)`);
  if (lastCycleMs > PERIOD_MS) {
    console.log(`   (the cycle that stopped started ${lastCycleMs.toFixed(0)} ms after the one before)`);
  }
  const frozen = rows.slice(timedOut);
  const joints = ['swing', 'boom', 'stick', 'bucket'].map((j) => `setpoint_${j}_deg`);
  for (const r of frozen) {
    assert.equal(r.status, 'safe_state');
    for (const j of joints) assert.equal(r[j], frozen[0][j], `the setpoint ${j} stays put in the safe state`);
  }
  console.log(`   last good frame at ${rows[lastGood].time_s} s, safe state ${ms.toFixed(0)} ms later, ` +
    `${frozen.length} cycles held`);
}

run(async (cleanup) => {
  const { simulator, station, browser, page, url } = await startAll(cleanup);
  console.log('1. the page loads, connects and shows the telemetry');
  await waitInPage(page, () => window.station.ready && window.station.live.connected && window.station.lastSample,
    null, 'the page to connect and a first moment');
  // Before the first good frame the controller holds in link_timeout; acknowledge at neutral.
  await acknowledge(page, []);
  console.log('2. a screenshot shows the spheres where the telemetry puts them');
  for (const preset of ['sidePreset', 'orbitPreset']) {
    await page.evaluate((p) => window.station.view[p](), preset);
    await sleep(500);
    await checkSpheresInScreenshot(page);
  }
  console.log('3. keys held with the dead-man move the machine');
  await deadManMoves(page);
  console.log('4. releasing the dead-man stops it (reach still held)');
  await releasedDeadManStops(page);
  console.log('5. closing the page stops the commands, and the controller\'s timeout the machine');
  const next = await closingThePageStops(browser, page, url);
  console.log('6. killing the station stops the machine within the link timeout plus one cycle');
  await killingTheStationStops(next, station, simulator);
});
