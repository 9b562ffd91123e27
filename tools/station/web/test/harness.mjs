// What the browser tests share: child processes whose output is read line by
// line, free ports, the system Chromium through puppeteer-core (it downloads
// nothing), the page's focus and held keys, the simulator's log.csv, and waits
// with generous timeouts (the machines are shared and noisy: the tests assert
// on content, never on time).
import { spawn } from 'node:child_process';
import dgram from 'node:dgram';
import fs from 'node:fs';
import assert from 'node:assert/strict';
import puppeteer from 'puppeteer-core';

export const GENEROUS_MS = 120000;
export { assert };

export class Child {
  constructor(name, command, args) {
    this.name = name;
    this.output = '';
    this.lines = [];
    this.waiters = [];
    this.proc = spawn(command, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    this.exited = new Promise((resolve) => this.proc.on('exit', (code, signal) => resolve({ code, signal })));
    for (const stream of [this.proc.stdout, this.proc.stderr]) {
      let partial = '';
      stream.on('data', (d) => {
        this.output += d;
        partial += d;
        const parts = partial.split('\n');
        partial = parts.pop();
        for (const l of parts) this.onLine(l);
      });
    }
  }

  onLine(line) {
    this.lines.push(line);
    this.waiters = this.waiters.filter((w) => !(w.re.test(line) && (w.resolve(line.match(w.re)), true)));
  }

  // The first line (already printed or to come) matching re.
  async waitFor(re, ms = GENEROUS_MS) {
    const seen = this.lines.find((l) => re.test(l));
    if (seen) return seen.match(re);
    return withTimeout(new Promise((resolve) => this.waiters.push({ re, resolve })), ms,
      () => `${this.name}: no line matching ${re}; output so far:\n${this.output}`);
  }

  kill(signal) { if (this.proc.exitCode === null) this.proc.kill(signal); }
}

export function withTimeout(promise, ms, what) {
  let timer;
  return Promise.race([promise, new Promise((_, reject) => {
    timer = setTimeout(() => reject(new Error(typeof what === 'function' ? what() : what)), ms);
  })]).finally(() => clearTimeout(timer));
}

export async function freeUdpPort() {
  const s = dgram.createSocket('udp4');
  await new Promise((resolve) => s.bind(0, '127.0.0.1', resolve));
  const port = s.address().port;
  await new Promise((resolve) => s.close(resolve));
  return port;
}

export async function launchBrowser() {
  return puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    // SwiftShader: WebGL on a machine without a GPU; no sandbox in CI containers.
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--window-size=1280,800'],
    defaultViewport: { width: 1280, height: 800 },
  });
}

// Polls fn in the page until it returns a truthy value.
export async function waitInPage(page, fn, arg, what, ms = GENEROUS_MS) {
  return withTimeout(page.waitForFunction(fn, { polling: 50, timeout: 0 }, arg).then((h) => h.jsonValue()), ms,
    `timed out waiting for ${what}`);
}

// A model, in the page, of what it should hold: the keys pressed and not let
// go since it last lost the focus or was hidden (window.modelKeys), and how
// often it lost it (window.focusLosses). The page (tools/station/web/app)
// forgets its held keys then, as it must (a key let go elsewhere sends it no
// keyup), and the browser repeats none of them when the focus comes back: a
// key still wanted is pressed again, as an operator would. Without the focus
// the page sends no input at all, not even a gamepad's.
export function modelFocus() {
  const held = (window.modelKeys = new Set());
  window.focusLosses = 0;
  window.addEventListener('keydown', (e) => held.add(e.code));
  window.addEventListener('keyup', (e) => held.delete(e.code));
  const lost = () => { held.clear(); ++window.focusLosses; };
  window.addEventListener('blur', lost);
  window.addEventListener('pagehide', lost);
  document.addEventListener('visibilitychange', () => { if (document.visibilityState !== 'visible') lost(); });
}

// The page in front, with the focus: what the operator sees and types into.
export async function toFront(page) {
  await page.bringToFront();
  await waitInPage(page, () => document.visibilityState === 'visible' && document.hasFocus(), null,
    'the page to be visible with the focus');
}

// The moments at both ends of a second, after one for the plant's lag to
// settle, with no fault latched, a new moment at its end, and the operator's
// input held all through it. A window that fails any of these is tried again
// (a loaded machine overruns a cycle of the sanitized simulator every few
// seconds) until the generous deadline, saying why. The test says, of its input:
//   held: what it is, for the messages ('reach held');
//   mark(): read just before the window (optional), given to
//   lost(mark): read after it, null if the input was held all through, or why not;
//   acknowledge(): clears a fault latched at its end;
//   holdAgain(): holds the input again when it was lost.
export async function faultFreeSecond(page, { held: what, mark, lost, acknowledge, holdAgain }) {
  const deadline = Date.now() + GENEROUS_MS;
  for (let attempt = 1; ; ++attempt) {
    await sleep(1000);  // the plant's lag settles
    const marked = mark ? await mark() : undefined;
    const held = await page.evaluate(() => window.station.lastSample);
    await sleep(1000);
    const after = await page.evaluate(() => ({ s: window.station.lastSample, status: window.station.status }));
    const lostWhy = await lost(marked);
    if (held.fault !== 'none' || after.s.fault !== 'none' || held.cycle === after.s.cycle || lostWhy) {
      assert.ok(Date.now() < deadline, `${attempt} tries without a fault-free second with ${what}`);
      const why = after.s.fault !== 'none' ? `fault ${after.s.fault}` : held.fault !== 'none' ? `fault ${held.fault}`
        : lostWhy || 'no new moment';
      console.log(`   (window ${attempt} tried again: ${why})`);
      if (after.s.fault !== 'none') await acknowledge();
      else if (lostWhy) await holdAgain();
      continue;
    }
    return { held, after };
  }
}

export function readCsv(path) {
  const [header, ...rows] = fs.readFileSync(path, 'utf8').trim().split('\n');
  const names = header.split(',');
  // The tests' runs have no commas in their phase names ("live").
  return rows.map((r) => Object.fromEntries(r.split(',').map((v, i) => [names[i], v])));
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Runs the test body, then ends every child and the browser, whatever happened.
export async function run(body) {
  const cleanup = [];
  try {
    await body(cleanup);
    console.log('PASS');
  } catch (e) {
    console.error(`FAIL: ${e.stack || e}`);
    process.exitCode = 1;
  } finally {
    for (const c of cleanup.reverse()) {
      try { await c(); } catch { /* already gone */ }
    }
  }
}

// The pixel at (x, y) of a PNG screenshot, decoded by the browser itself.
export async function pixelsAt(page, png, points) {
  return page.evaluate(async (data, pts) => {
    const img = new Image();
    img.src = `data:image/png;base64,${data}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return pts.map(([x, y]) => Array.from(g.getImageData(Math.round(x), Math.round(y), 1, 1).data.slice(0, 3)));
  }, png, points);
}
