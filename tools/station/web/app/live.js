// The live link to the station: the WebSocket (moments, return frames,
// soil), and the operator's input sent at 50 Hz while the page has the
// focus. Losing the focus, hiding or closing the page stops the commands:
// the station sends no more frames, and the controller's timeout stops the machine.
const $ = (id) => document.getElementById(id);
const SEND_PERIOD_MS = 20;

export class LiveLink {
  constructor(input, handlers) {
    this.input = input;
    this.handlers = handlers;
    this.connected = false;
    this.active = false;  // this page is sending input
    this.samples = 0;
    this.connect();
    setInterval(() => this.tick(), SEND_PERIOD_MS);
    const stop = () => this.stop();
    window.addEventListener('blur', stop);
    window.addEventListener('pagehide', stop);
    document.addEventListener('visibilitychange', () => { if (document.visibilityState !== 'visible') stop(); });
  }

  connect() {
    this.ws = new WebSocket(`ws://${location.host}/ws`);
    this.ws.onopen = () => { this.connected = true; $('ws-state').textContent = 'connected'; };
    this.ws.onclose = () => {
      this.connected = false;
      this.active = false;
      $('ws-state').textContent = 'disconnected: retrying';
      setTimeout(() => this.connect(), 1000);
    };
    this.ws.onmessage = (e) => {
      const m = JSON.parse(e.data);
      if (m.type === 'sample') { ++this.samples; this.handlers.sample(m); }
      else if (m.type === 'status') this.handlers.status(m);
      else if (m.type === 'soil') this.handlers.soil(m.cells);
      else if (m.type === 'error') console.warn(m.what);
    };
  }

  focused() { return document.visibilityState === 'visible' && document.hasFocus() && this.enabled(); }
  enabled() { return this.handlers.enabled(); }

  tick() {
    const i = this.input.read();
    $('deadman').textContent = i.deadman ? 'HELD' : 'released';
    if (!this.connected || !this.focused()) {
      if (this.active) this.stop();
      return;
    }
    this.active = true;
    this.ws.send(JSON.stringify({ type: 'input', deadman: i.deadman, ack: i.ack, axes: i.axes }));
  }

  stop() {
    this.input.keys.clear();
    if (this.connected && this.active) this.ws.send(JSON.stringify({ type: 'stop' }));
    this.active = false;
  }
}
