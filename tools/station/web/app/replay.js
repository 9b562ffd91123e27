// Replay of a recorded run (the station's --replay: a simulator log.csv or
// a board's TLM lines): a time slider, a speed, play/pause, and jumps to the
// next contact or fault, and the controller's incursion log when the
// recording has one. The soil is replayed from the station's cut cells.
const $ = (id) => document.getElementById(id);

export class Replay {
  constructor(doc, handlers) {
    this.doc = doc;
    this.handlers = handlers;
    this.samples = doc.samples;
    this.index = 0;
    this.playing = false;
    this.ended = false;
    this.soilApplied = -1;  // index into doc.soil of the last applied step
    const slider = $('replay-slider');
    slider.max = String(this.samples.length - 1);
    slider.addEventListener('input', () => this.seek(Number(slider.value)));
    $('replay-name').textContent = doc.name;
    $('replay-play').addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    $('replay-next-contact').addEventListener('click', () => this.next('contact'));
    $('replay-next-fault').addEventListener('click', () => this.next('fault'));
    this.showIncursions(doc.incursions);
  }

  // The controller's incursion log (its INC lines): a summary and one entry
  // a line; a click jumps to where the incursion began.
  showIncursions(log) {
    const list = $('incursion-list');
    list.textContent = '';
    if (!log || log.count === 0) return;
    $('incursion-summary').textContent = `${log.count} (${log.warning} warning, ${log.stop} stop), least ` +
      `${log.least_mm.toFixed(0)} mm, longest ${log.longest_s.toFixed(2)} s${log.lost ? `, ${log.lost} lost` : ''}`;
    for (const e of log.list) {
      const li = document.createElement('li');
      li.className = e.zone;
      li.textContent = `${e.t.toFixed(2)} s ${e.name}: ${e.zone}, ${e.dur.toFixed(2)} s, min ` +
        `${e.min_mm.toFixed(0)} mm (${e.outcome})${e.open ? ', open at the end' : ''}`;
      if (e.i >= 0) li.addEventListener('click', () => this.seek(e.i));
      list.appendChild(li);
    }
  }

  speed() { return Number($('replay-speed').value) || 1; }

  play() {
    if (this.index >= this.samples.length - 1) this.seek(0);
    this.playing = true;
    this.ended = false;
    $('replay-play').textContent = 'Pause';
    let last = performance.now();
    const step = (now) => {
      if (!this.playing) return;
      const t = this.samples[this.index].t + (now - last) / 1000 * this.speed();
      last = now;
      let i = this.index;
      while (i + 1 < this.samples.length && this.samples[i + 1].t <= t) ++i;
      this.seek(i);
      if (i >= this.samples.length - 1) {
        this.pause();
        this.ended = true;
        return;
      }
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  pause() { this.playing = false; $('replay-play').textContent = 'Play'; }

  // Jumps to the start of the next contact (or fault) after the current moment.
  next(kind) {
    const e = this.doc.events.find((ev) => ev.kind === kind && ev.i > this.index);
    if (e) this.seek(e.i);
    return e ? e.i : -1;
  }

  seek(i) {
    i = Math.max(0, Math.min(this.samples.length - 1, i | 0));
    const back = i < this.index;
    this.index = i;
    $('replay-slider').value = String(i);
    const s = this.samples[i];
    $('replay-time').textContent = `${s.t.toFixed(2)} s / ${this.samples[this.samples.length - 1].t.toFixed(2)} s`;
    this.handlers.path(this.samples, i, back);
    this.applySoil(i, back);
    this.handlers.sample(s);
  }

  applySoil(i, back) {
    const steps = this.doc.soil;
    if (back) { this.handlers.soilReset(); this.soilApplied = -1; }
    while (this.soilApplied + 1 < steps.length && steps[this.soilApplied + 1].i <= i) {
      this.handlers.soil(steps[++this.soilApplied].cells);
    }
  }
}
