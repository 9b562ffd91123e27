// The panels beside the view: filter outcome and Λ, status and fault, the
// warning zone, the per-link clearance bars against k, the link's state, age
// and counters.
const COUNTERS = ['good', 'corruption', 'repetition', 'loss', 'wrong order', 'insertion', 'delay', 'masquerade',
  'addressing'];
const $ = (id) => document.getElementById(id);

export class Panels {
  constructor(model, k_m) {
    this.k_mm = k_m * 1000;
    $('k-label').textContent = `k = ${(k_m * 1000).toFixed(0)} mm`;
    this.bars = model.links.map((link) => {
      const row = document.createElement('div');
      row.className = 'bar';
      row.innerHTML = `<span></span><div class="track"><div class="fill"></div><div class="k"></div></div><span>–</span>`;
      row.firstChild.textContent = link.name;
      $('bars').appendChild(row);
      return { fill: row.querySelector('.fill'), k: row.querySelector('.k'), value: row.lastChild };
    });
    // The bars span 0 to 4k: k sits at a quarter.
    for (const b of this.bars) b.k.style.left = '25%';
    const table = $('counters');
    for (let i = 0; i < COUNTERS.length; i += 2) {
      const tr = table.insertRow();
      for (let j = i; j < Math.min(i + 2, COUNTERS.length); ++j) {
        tr.insertCell().textContent = COUNTERS[j];
        tr.insertCell().id = `ctr-${j}`;
      }
    }
  }

  // A moment from the telemetry (live or replay).
  showSample(s) {
    $('outcome').textContent = s.mode;
    $('lambda').textContent = s.lam.join(' ');
    this.showState(s.status, s.fault, s.ls, s.age, s.ctr);
    this.showClearances(s.cl);
    this.showZone(s.zones);
    this.showSelf(s.self);
  }

  // The worst zone of any link, as the machine's warning lamp shows it (none from a log.csv).
  showZone(zones) {
    const order = ['clear', 'warning', 'stop', 'unknown'];
    const worst = (zones || []).reduce((w, z) => (order.indexOf(z) > order.indexOf(w) ? z : w), 'clear');
    $('zone').textContent = zones && zones.length ? worst : '–';
    $('zone').className = worst;
  }

  // Self-collision: the closest configured link pair, against k.
  showSelf(self) {
    const cell = $('self');
    if (!cell) return;
    if (!self) {
      cell.textContent = 'off';
      cell.className = '';
      return;
    }
    cell.textContent = `${self.pair} ${self.mm > 9999 ? '> 10 m' : `${self.mm.toFixed(0)} mm`}`;
    cell.className = self.mm < this.k_mm ? 'safe' : 'ok';
  }

  // The machine's return frame (live), when no telemetry shows more.
  showReturn(r, haveTelemetry) {
    $('return-age').textContent = `${r.age_ms.toFixed(0)} ms ago, seq ${r.seq}`;
    if (haveTelemetry) return;
    this.showState(r.status, r.fault, r.ls, r.link_age_ms, r.ctr);
    this.showClearances(r.cl);
  }

  showState(status, fault, linkState, age, counters) {
    const safe = status === 'safe_state' || fault !== 'none';
    $('status').textContent = status;
    $('status').className = safe ? 'safe' : 'ok';
    $('fault').textContent = fault;
    $('fault').className = fault === 'none' ? 'ok' : 'safe';
    $('link-state').textContent = linkState;
    $('link-state').className = linkState === 'ok' ? 'ok' : 'safe';
    $('link-age').textContent = age === null || age === undefined ? 'none yet' : `${age.toFixed(0)} ms`;
    counters.forEach((n, i) => {
      const cell = $(`ctr-${i}`);
      cell.textContent = n;
      cell.className = i > 0 && n > 0 ? 'bad' : '';
    });
    const banner = document.getElementById('banner');
    banner.textContent = safe ? `SAFE STATE: ${fault}` : '';
    banner.classList.toggle('shown', safe);
  }

  showClearances(cl) {
    this.bars.forEach((b, l) => {
      const mm = cl[l];
      if (mm === undefined) return;
      const f = Math.max(0, Math.min(1, mm / (4 * this.k_mm)));
      b.fill.style.width = `${(f * 100).toFixed(1)}%`;
      b.fill.className = 'fill' + (mm < this.k_mm ? ' below' : mm < 2 * this.k_mm ? ' near' : '');
      b.value.textContent = mm > 9999 ? '> 10 m' : `${mm.toFixed(0)} mm`;
    });
  }
}
