// The operator station's page: the live view and the replay, one at a time.
import { View3D } from './view3d.js';
import { Panels } from './panels.js';
import { OperatorInput, loadMapping, saveMapping, checkMapping, DEFAULT_MAPPING } from './input.js';
import { LiveLink } from './live.js';
import { Replay } from './replay.js';

const $ = (id) => document.getElementById(id);
// What the browser tests read.
const station = (window.station = { ready: false, mode: 'live', lastSample: null, status: null });
// ?observe: a second screen that shows the machine and never drives it.
const observer = new URLSearchParams(location.search).has('observe');

async function main() {
  const config = await (await fetch('/api/config')).json();
  station.config = config;
  const view = (station.view = new View3D($('view')));
  view.setModel(config.model, config.k_m);
  if (config.soil) view.setSoil(config.soil);
  else view.floorGrid(0);
  if (config.obstacles) await view.loadSite('/api/site.gltf');
  const panels = new Panels(config.model, config.k_m);
  const input = new OperatorInput(loadMapping());
  $('keys-hint').textContent = observer ? 'Observing: this page never drives the machine.' : input.hint();
  setupMapping(input);
  const show = (s) => {
    const first = !station.lastSample;
    station.lastSample = s;
    view.setPose(s);
    panels.showSample(s);
    if (first) view.orbitPreset();  // frames the machine once its pose is known
  };
  const live = (station.live = startLive(config, input, view, panels, show));
  const replay = config.replay ? (station.replay = await startReplay(view, show)) : null;
  const setMode = (mode) => {
    station.mode = mode;
    $('mode-live').classList.toggle('active', mode === 'live');
    $('mode-replay').classList.toggle('active', mode === 'replay');
    $('live-section').hidden = mode !== 'live';
    $('replay-section').hidden = mode !== 'replay';
    view.clearPath();
    live.lastPathTeeth = null;
    if (mode === 'replay' && replay) { view.resetSoil(); replay.soilApplied = -1; replay.seek(0); }
    if (mode === 'live') { live.stop(); view.resetSoil(); }
  };
  $('mode-live').disabled = !config.live;
  $('mode-replay').disabled = !config.replay;
  $('mode-live').onclick = () => setMode('live');
  $('mode-replay').onclick = () => setMode('replay');
  setMode(config.live || !config.replay ? 'live' : 'replay');
  $('preset-side').onclick = () => view.sidePreset();
  $('preset-plan').onclick = () => view.planPreset();
  $('preset-orbit').onclick = () => view.orbitPreset();
  station.setMode = setMode;
  station.ready = true;
}

function startLive(config, input, view, panels, show) {
  const live = new LiveLink(input, {
    enabled: () => station.mode === 'live' && config.live && !observer,
    sample: (s) => {
      station.lastLiveSample = s;
      if (station.mode !== 'live') return;
      show(s);
      // The teeth path: a point every centimetre.
      const t = s.teeth, p = live.lastPathTeeth;
      if (!p || Math.hypot(t[0] - p[0], t[1] - p[1], t[2] - p[2]) > 0.01) { view.addPathPoint(t); live.lastPathTeeth = t; }
    },
    status: (m) => {
      station.status = m;
      $('sending').textContent = m.sending ? `sending (${m.frames_sent})` : 'stopped';
      $('command').textContent = m.command.join(' ');
      if (m.ret && station.mode === 'live') panels.showReturn(m.ret, live.samples > 0);
    },
    soil: (cells) => { if (station.mode === 'live') view.updateSoil(cells); },
  });
  return live;
}

async function startReplay(view, show) {
  const doc = await (await fetch('/api/replay')).json();
  return new Replay(doc, {
    sample: show,
    soil: (cells) => view.updateSoil(cells),
    soilReset: () => view.resetSoil(),
    path: (samples, i, back) => {
      if (back || i < view.pathCount) view.clearPath();
      for (let j = view.pathCount; j <= i; ++j) view.addPathPoint(samples[j].teeth);
    },
  });
}

function setupMapping(input) {
  const text = $('mapping');
  text.value = JSON.stringify(input.mapping, null, 1);
  $('mapping-save').onclick = () => {
    try {
      input.mapping = checkMapping(JSON.parse(text.value));
      saveMapping(input.mapping);
      $('mapping-error').textContent = 'saved';
      $('keys-hint').textContent = input.hint();
    } catch (e) {
      $('mapping-error').textContent = `not saved: ${e.message}`;
    }
  };
  $('mapping-reset').onclick = () => { text.value = JSON.stringify(DEFAULT_MAPPING, null, 1); };
}

main().catch((e) => {
  station.error = String(e);
  document.getElementById('banner').textContent = `station page failed: ${e}`;
  document.getElementById('banner').classList.add('shown');
});
