// The operator's input: the keyboard or a gamepad (Gamepad API), a dead-man
// that must be held, and a mapping to reach, swing, lift and curl that the
// operator can change (saved in localStorage).
export const DEFAULT_MAPPING = {
  deadman: { key: 'Space', button: 4 },
  acknowledge: { key: 'Enter', button: 0 },
  keyboard_deflection: 0.6,
  gamepad_deadzone: 0.12,
  axes: {
    reach: { plus: 'KeyW', minus: 'KeyS', gamepad_axis: 1, invert: true },
    swing: { plus: 'KeyA', minus: 'KeyD', gamepad_axis: 0, invert: true },
    lift: { plus: 'ArrowUp', minus: 'ArrowDown', gamepad_axis: 3, invert: true },
    curl: { plus: 'KeyE', minus: 'KeyQ', gamepad_axis: 2, invert: false },
  },
};
const AXES = ['reach', 'swing', 'lift', 'curl'];
const STORE = 'stickslip-station-mapping';

// Throws an Error saying what is wrong with a mapping.
export function checkMapping(m) {
  const isKey = (k) => typeof k === 'string' && k.length > 0 && k.length < 40;
  const isIndex = (i) => Number.isInteger(i) && i >= 0 && i < 32;
  if (typeof m !== 'object' || m === null) throw new Error('expected an object');
  for (const b of ['deadman', 'acknowledge']) {
    if (!m[b] || !isKey(m[b].key) || !isIndex(m[b].button)) throw new Error(`${b}: expected {key, button}`);
  }
  if (!(m.keyboard_deflection > 0 && m.keyboard_deflection <= 1)) throw new Error('keyboard_deflection: (0, 1]');
  if (!(m.gamepad_deadzone >= 0 && m.gamepad_deadzone < 1)) throw new Error('gamepad_deadzone: [0, 1)');
  for (const a of AXES) {
    const x = m.axes && m.axes[a];
    if (!x || !isKey(x.plus) || !isKey(x.minus) || !isIndex(x.gamepad_axis) || typeof x.invert !== 'boolean') {
      throw new Error(`axes.${a}: expected {plus, minus, gamepad_axis, invert}`);
    }
  }
  return m;
}

export function loadMapping() {
  try {
    return checkMapping(JSON.parse(localStorage.getItem(STORE)));
  } catch {
    return structuredClone(DEFAULT_MAPPING);
  }
}

export function saveMapping(m) { localStorage.setItem(STORE, JSON.stringify(checkMapping(m))); }

export class OperatorInput {
  constructor(mapping) {
    this.mapping = mapping;
    this.keys = new Set();
    window.addEventListener('keydown', (e) => {
      if (e.target && e.target.tagName === 'TEXTAREA') return;
      this.keys.add(e.code);
      if (Object.values(this.mapping.axes).some((a) => a.plus === e.code || a.minus === e.code) ||
          e.code === this.mapping.deadman.key) e.preventDefault();
    });
    window.addEventListener('keyup', (e) => this.keys.delete(e.code));
    // A key released while the page had no focus never sends keyup: forget them all.
    window.addEventListener('blur', () => this.keys.clear());
  }

  // {deadman, ack, axes: [reach, swing, lift, curl] in [-1, 1]}.
  read() {
    const m = this.mapping;
    const pad = (navigator.getGamepads ? Array.from(navigator.getGamepads()) : []).find((g) => g && g.connected);
    const button = (i) => !!(pad && pad.buttons[i] && pad.buttons[i].pressed);
    const deadman = this.keys.has(m.deadman.key) || button(m.deadman.button);
    const ack = this.keys.has(m.acknowledge.key) || button(m.acknowledge.button);
    const axes = AXES.map((name) => {
      const a = m.axes[name];
      let v = (this.keys.has(a.plus) ? 1 : 0) - (this.keys.has(a.minus) ? 1 : 0);
      v *= m.keyboard_deflection;
      if (pad && pad.axes.length > a.gamepad_axis) {
        let g = pad.axes[a.gamepad_axis] * (a.invert ? -1 : 1);
        g = Math.abs(g) < m.gamepad_deadzone ? 0 : g;
        if (Math.abs(g) > Math.abs(v)) v = g;
      }
      return Math.max(-1, Math.min(1, Number.isFinite(v) ? v : 0));
    });
    return { deadman, ack, axes };
  }

  hint() {
    const arrows = { ArrowUp: '↑', ArrowDown: '↓', ArrowLeft: '←', ArrowRight: '→' };
    const k = (code) => arrows[code] || code.replace(/^Key|^Digit/, '');
    const m = this.mapping, a = m.axes;
    const pair = (x) => `${k(x.plus)}/${k(x.minus)}`;
    return `Hold ${k(m.deadman.key)} (dead-man) and drive: reach ${pair(a.reach)}, swing ${pair(a.swing)}, ` +
      `lift ${pair(a.lift)}, curl ${pair(a.curl)}. ${k(m.acknowledge.key)} acknowledges a fault at neutral ` +
      '(needed once at the start). A gamepad works too.';
  }
}
