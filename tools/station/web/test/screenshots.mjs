// The pictures in docs/station.md: the corner site driven live with the
// keyboard (down onto the stencil's floor, then out along it), and the
// recorded corner dig in replay. Not a test: run by hand after a release build,
//   node screenshots.mjs BUILD_DIR OUT_DIR(with paper-corner.img, corner-run/log.csv) DOCS_DIR
import path from 'node:path';
import { Child, freeUdpPort, launchBrowser, waitInPage, run, sleep } from './harness.mjs';

const [build, out, docs] = process.argv.slice(2);
const ref = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../../reference');
const image = path.join(out, 'paper-corner.img');

async function hold(page, keys, ms) {
  for (const k of keys) await page.keyboard.down(k);
  const until = Date.now() + ms;
  while (Date.now() < until) {
    const fault = await page.evaluate(() => window.station.lastSample && window.station.lastSample.fault);
    if (fault && fault !== 'none') {
      for (const k of keys) await page.keyboard.up(k);
      await page.keyboard.down('Enter');
      await sleep(300);
      await page.keyboard.up('Enter');
      for (const k of keys) await page.keyboard.down(k);
    }
    await sleep(100);
  }
  for (const k of keys) await page.keyboard.up(k);
}

run(async (cleanup) => {
  const telemetry = await freeUdpPort();
  const sim = new Child('sim', path.join(build, 'bin/stickslip-sim'), ['run', '--live', '--port', '0',
    '--telemetry-port', String(telemetry), '--duration-s', '600', '--tables', image,
    '--machine', path.join(ref, 'machines/excavator-20t.json'), '--scenario', path.join(ref, 'scenarios/paper-corner.json'),
    '--out', path.join(out, 'screenshot-live'), '--quiet']);
  cleanup.push(() => sim.kill('SIGINT'));
  const port = (await sim.waitFor(/UDP 127\.0\.0\.1:(\d+)/))[1];
  const station = new Child('station', path.join(build, 'bin/stickslip-station'), ['--tables', image, '--udp',
    `127.0.0.1:${port}`, '--telemetry-port', String(telemetry), '--http-port', '0',
    '--site', path.join(ref, 'sites/paper-corner.json'), '--replay', path.join(out, 'corner-run/log.csv')]);
  cleanup.push(() => station.kill('SIGINT'));
  const url = `http://127.0.0.1:${(await station.waitFor(/page at http:\/\/127\.0\.0\.1:(\d+)\//))[1]}/`;
  const browser = await launchBrowser();
  cleanup.push(() => browser.close());
  const page = await browser.newPage();
  await page.goto(url);
  await waitInPage(page, () => window.station.ready && window.station.lastSample, null, 'the live page');
  await page.keyboard.down('Enter');
  await waitInPage(page, () => window.station.lastSample.fault === 'none', null, 'the acknowledgement');
  await page.keyboard.up('Enter');
  await hold(page, ['Space', 'ArrowDown'], 5000);
  await hold(page, ['Space', 'KeyW', 'ArrowDown'], 6000);
  await page.evaluate(() => window.station.view.orbitPreset());
  // The picture when the bucket slides along the stencil (a loaded machine can overrun a cycle: acknowledged).
  const keys = ['Space', 'KeyW', 'ArrowDown'];
  const seen = {};
  for (const k of keys) await page.keyboard.down(k);
  for (const until = Date.now() + 60000; Date.now() < until;) {
    const s = await page.evaluate(() => window.station.lastSample);
    seen[`${s.fault}/${s.mode}`] = (seen[`${s.fault}/${s.mode}`] || 0) + 1;
    if (s.fault === 'none' && s.mode.startsWith('slid')) break;
    if (s.fault !== 'none') {
      for (const k of keys) await page.keyboard.up(k);
      await page.keyboard.down('Enter');
      await sleep(150);
      await page.keyboard.up('Enter');
      for (const k of keys) await page.keyboard.down(k);
    }
    await sleep(20);
  }
  console.log(JSON.stringify(seen));
  await page.screenshot({ path: path.join(docs, 'station-live.png') });
  for (const k of ['Space', 'KeyW', 'ArrowDown']) await page.keyboard.up(k);

  await page.evaluate(() => window.station.setMode('replay'));
  await page.evaluate(() => {
    const r = window.station.replay;
    r.seek(Math.floor(r.samples.length * 0.7));
  });
  await page.evaluate(() => window.station.view.sidePreset());
  await sleep(1500);
  await page.screenshot({ path: path.join(docs, 'station-replay.png') });
});
