// The replay of a recorded run in a real browser: the recording loads, plays
// to its end at a high speed, the slider follows, the jump to the next
// contact lands on a contact, the incursion log of a telemetry stream is
// listed entry by entry, and the soil is cut when a site is given.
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
  const lines = fs.readFileSync(log, 'utf8').trim().split('\n');
  // A telemetry stream has the OUT and INC lines among its TLM lines.
  const rows = log.endsWith('.csv') ? lines.length - 1 : lines.filter((l) => l.includes('TLM ')).length;
  assert.equal(info.n, rows, 'every recorded cycle is in the replay');
  console.log(`${info.n} moments, ${info.events.length} contact/fault starts, ${info.soilSteps} soil steps`);

  // The incursion log: every INC line of the recording listed, and a click lands where it began.
  const incLines = lines.filter((l) => l.startsWith('INC '));
  const shown = await page.evaluate(() => ({
    items: [...document.querySelectorAll('#incursion-list li')].map((li) => ({ text: li.textContent, zone: li.className })),
    summary: document.getElementById('incursion-summary').textContent,
    log: window.station.replay.doc.incursions,
  }));
  assert.equal(shown.items.length, incLines.length, 'the page lists every incursion of the recording');
  if (incLines.length > 0) {
    assert.ok(shown.summary.startsWith(`${incLines.length} (`), `the summary counts them: "${shown.summary}"`);
    incLines.forEach((l, n) => {
      const zone = / zone=(\w+)/.exec(l)[1];
      assert.equal(shown.items[n].zone, zone, `incursion ${n} is shown with its zone`);
      assert.equal(shown.log.list[n].cycles, Number(/ cycles=(\d+)/.exec(l)[1]), `incursion ${n}'s cycles`);
    });
    const first = shown.log.list[0];
    const at = await page.evaluate(() => {
      document.querySelector('#incursion-list li').click();
      return { i: window.station.replay.index, cycle: window.station.replay.samples[window.station.replay.index].cycle,
        zone: document.getElementById('zone').textContent };
    });
    assert.equal(at.i, first.i, 'a click on an incursion jumps to where it began');
    assert.equal(at.cycle, Number(/ cycle=(\d+)/.exec(incLines[0])[1]), 'the cycle of its first line');
    assert.notEqual(at.zone, 'clear', 'and the lamp shows a zone there');
    console.log(`${incLines.length} incursions listed: ${shown.summary}`);
  }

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
