// Replay of a recorded run (the station's --replay: a simulator log.csv or
// a board's TLM lines): a time slider, a speed, play/pause, and jumps to the
// next contact or fault. The soil is replayed from the station's cut cells.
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
