// The replay of a recorded run in a real browser: the recording loads, plays
// to its end at a high speed, the slider follows, the jump to the next
// contact lands on a contact, and the soil is cut when a site is given.
// usage: node replay.test.mjs STATION TABLES LOG [SITE] OUT_DIR
import fs from 'node:fs';
import path from 'node:path';
import { Child, assert, launchBrowser, waitInPage, run } from './harness.mjs';

const args = process.argv.slice(2);
const [stationBin, tables, log] = args;
const site = args.length > 4 ? args[3] : null;
const out = args[args.length - 1];

run(async (cleanup) => {
  fs.mkdirSync(out, { recursive: true });
  const station = new Child('stickslip-station', stationBin, ['--tables', tables, '--replay', log,
    '--http-port', '0', '--telemetry-port', '0', ...(site ? ['--site', site] : [])]);
  cleanup.push(() => station.kill('SIGKILL'));
  const url = `http://127.0.0.1:${(await station.waitFor(/page at http:\/\/127\.0\.0\.1:(\d+)\//))[1]}/`;
  const browser = await launchBrowser();
  cleanup.push(() => browser.close());
  const page = await browser.newPage();
  page.on('pageerror', (e) => console.log(`page error: ${e}`));
  await page.goto(url);
  await waitInPage(page, () => window.station.ready && window.station.replay, null, 'the page with its replay');
  const info = await page.evaluate(() => ({
    mode: window.station.mode, n: window.station.replay.samples.length,
    events: window.station.replay.doc.events, soilSteps: window.station.replay.doc.soil.length,
  }));
  assert.equal(info.mode, 'replay', 'without a controller the page opens in replay');
  const rows = fs.readFileSync(log, 'utf8').trim().split('\n').length - (log.endsWith('.csv') ? 1 : 0);
  assert.equal(info.n, rows, 'every recorded cycle is in the replay');
  console.log(`${info.n} moments, ${info.events.length} contact/fault starts, ${info.soilSteps} soil steps`);

  const contact = info.events.find((e) => e.kind === 'contact');
  assert.ok(contact, 'the run has a contact to jump to');
  const landed = await page.evaluate(() => {
    document.getElementById('replay-next-contact').click();
    return { i: window.station.replay.index, mode: window.station.lastSample.mode };
  });
  assert.equal(landed.i, contact.i, 'next contact jumps to the first contact');
  assert.notEqual(landed.mode, 'free', 'and the filter acts there');

  await page.evaluate(() => window.station.replay.seek(0));
  await page.select('#replay-speed', '32');
  await page.click('#replay-play');
  await waitInPage(page, () => window.station.replay.ended, null, 'the replay to play to its end', 300000);
  const end = await page.evaluate(() => ({
    i: window.station.replay.index, slider: Number(document.getElementById('replay-slider').value),
    path: window.station.view.pathCount, t: window.station.lastSample.t,
  }));
  assert.equal(end.i, info.n - 1, 'the replay ended on the last moment');
  assert.equal(end.slider, info.n - 1, 'the slider followed it');
  assert.equal(end.path, info.n, 'the teeth path holds every moment');
  if (site) {
    assert.ok(info.soilSteps > 0, 'the bucket cut the soil');
    const cut = await page.evaluate(() => {
      const v = window.station.view.soil;
      const a = v.mesh.geometry.attributes.position;
      let n = 0;
      for (let i = 0; i < a.count; ++i) if (a.getZ(i) < v.initial[i] / 1000 - 0.05) ++n;
      return n;
    });
    assert.ok(cut > 50, `the shown soil is cut at the end (${cut} cells lowered by more than 5 cm)`);
  }
  await page.evaluate(() => window.station.view.sidePreset());
  await new Promise((r) => setTimeout(r, 500));
  await page.screenshot({ path: path.join(out, 'replay.png') });
  console.log(`played to ${end.t} s`);
});
