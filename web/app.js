// Tandem's page: connects to the Foxglove WebSocket stream of `tandem serve` (live or replay),
// draws /capsules in 3D, plots /plot/*, the Gantt of /schedule and the log of /events, and
// drives a replay (pause, step, seek). Channels: docs/live-view.md. window.__tandem is the
// test hook (web/test/page.test.cjs).

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { FoxgloveClient } from './foxglove_client.js';
import { Plot, PLOT_SPECS } from './plots.js';
import { Gantt } from './gantt.js';
import { EventLog } from './event_log.js';

const TOPICS = ['/capsules', '/scene', '/plot/safety', '/plot/interaction', '/plot/intention',
                '/schedule', '/events'];
const PANEL_REFRESH_S = 0.1;  // plots, Gantt and log redraw at 10 Hz, the 3D view every frame

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const wsUrl = params.get('ws') || `ws://${location.host}/`;

const view = globalThis.TandemScene3D.create(THREE, OrbitControls, $('view3d'));
const plots = new Map();  // topic -> [Plot]
const gantt = new Gantt($('gantt'), { onSeek: seek });
const events = new EventLog($('events'), { onSeek: seek });

const state = {
  mode: 'live', duration: NaN, paused: false, lastTime: NaN, frame: null, dirtyFrame: false,
  frames: 0, seeking: false, messages: {}, ds: NaN,
};

// Test hook: read by the browser test, harmless otherwise.
window.__tandem = {
  get frames() { return state.frames; },
  get robotCapsules() { return view.stats.robotCapsules; },
  get personCapsules() { return view.stats.personCapsules; },
  get pixelRatio() { return view.stats.pixelRatio; },
  get lastTime() { return state.lastTime; },
  get messages() { return Object.assign({}, state.messages); },
  get mode() { return state.mode; },
  get paused() { return state.paused; },
  /// What the Gantt drew last: { workers, bars, estimates } (OE-DTW predicted ends).
  get gantt() { return Object.assign({}, gantt.stats); },
  /// The plotted clearance (m) of /plot/safety nearest t (s), null before any sample.
  clearanceAt(t) {
    const p = plots.get('/plot/safety');
    return p ? p[0].store.valueAt('clearance_m', t) : null;
  },
  /// The time (s) of the /plot/safety sample nearest t.
  sampleTimeAt(t) {
    const p = plots.get('/plot/safety');
    if (!p) return null;
    const i = p[0].store.nearest(t);
    return i < 0 ? null : p[0].store.t[i];
  },
};

function ensurePlots(topic) {
  if (plots.has(topic) || !PLOT_SPECS[topic]) return;
  // Keep the channels' order of PLOT_SPECS whatever order they are advertised in.
  const container = $('plots');
  const group = document.createElement('div');
  group.dataset.topic = topic;
  const order = Object.keys(PLOT_SPECS);
  const after = [...container.children].find((c) => order.indexOf(c.dataset.topic) > order.indexOf(topic));
  container.insertBefore(group, after || null);
  const list = PLOT_SPECS[topic].map((spec) => {
    const p = new Plot(group, spec, { onSeek: seek });
    p.setDuration(state.duration);
    return p;
  });
  plots.set(topic, list);
}

function pointsOf(line) {
  // A foxglove.LinePrimitive's points in world (its pose applied).
  const pose = line.pose || {};
  const p = pose.position || { x: 0, y: 0, z: 0 };
  const q = pose.orientation || { x: 0, y: 0, z: 0, w: 1 };
  const rot = new THREE.Quaternion(q.x, q.y, q.z, q.w);
  const v = new THREE.Vector3();
  return (line.points || []).map((pt) => {
    v.set(pt.x, pt.y, pt.z).applyQuaternion(rot);
    return [v.x + p.x, v.y + p.y, v.z + p.z];
  });
}

function onScene(msg) {
  const paths = {};
  for (const e of msg.entities || []) {
    if (e.id === 'path/nominal' && e.lines?.length) paths.nominal = pointsOf(e.lines[0]);
    if (e.id === 'path/executed' && e.lines?.length) paths.executed = pointsOf(e.lines[0]);
  }
  if (paths.nominal || paths.executed) view.setPaths(paths);
}

function onMessage(topic, t, msg) {
  state.messages[topic] = (state.messages[topic] || 0) + 1;
  const time = typeof msg.t === 'number' ? msg.t : t;  // (a raw /scene text has no .t)
  if (topic === '/capsules') {
    state.frame = msg;
    state.dirtyFrame = true;
    state.lastTime = time;
    if (typeof msg.d_s === 'number') state.ds = msg.d_s;
  } else if (topic === '/scene') {
    // The whole scene at 50 Hz, the tip paths in it once a second: parse only those.
    if (msg.includes('"path/')) onScene(JSON.parse(msg));
  } else if (topic === '/schedule') {
    $('gantt-panel').hidden = false;
    gantt.set(msg);
  } else if (topic === '/events') {
    events.add(time, msg);
    $('event-count').textContent = `${events.count}`;
  } else if (PLOT_SPECS[topic]) {
    ensurePlots(topic);
    for (const p of plots.get(topic)) p.add(time, msg);
  }
  // The replay time is the last 3D frame's; a run without /capsules goes by its other messages.
  if (!state.messages['/capsules'] && topic !== '/schedule')
    state.lastTime = isFinite(state.lastTime) ? Math.max(state.lastTime, time) : time;
}

function setStatus(text, ok) {
  $('status').textContent = text;
  $('status-dot').className = 'dot ' + (ok ? 'ok' : 'bad');
}

const client = new FoxgloveClient(wsUrl, TOPICS, {
  onOpen: () => setStatus('connected', true),
  onClose: () => setStatus('disconnected', false),
  onServerInfo: (info) => {
    const md = info.metadata || {};
    state.mode = md['tandem.mode'] || 'live';
    state.duration = parseFloat(md['tandem.duration_s']);
    $('scenario').textContent = [info.name, md['tandem.scenario']].filter(Boolean).join(' · ');
    setStatus(state.mode === 'replay' ? 'replay' : 'live', true);
    const replay = state.mode === 'replay';
    for (const id of ['btn-pause', 'btn-step', 'seek']) $(id).disabled = !replay;
    if (state.duration > 0) $('seek').max = String(state.duration);
    for (const list of plots.values()) for (const p of list) p.setDuration(state.duration);
    gantt.duration = state.duration;
  },
  onAdvertise: (channels) => {
    for (const ch of channels) {
      ensurePlots(ch.topic);
      if (ch.topic === '/schedule') $('gantt-panel').hidden = false;
    }
  },
  onMessage,
}, ['/scene']);

function seek(t) {
  if (state.mode !== 'replay' || !isFinite(t)) return;
  const time = Math.max(0, state.duration > 0 ? Math.min(t, state.duration) : t);
  client.replay('seek', time);
}

function setPaused(paused) {
  state.paused = paused;
  $('btn-pause').textContent = paused ? '▶' : '❚❚';
  client.replay(paused ? 'pause' : 'resume');
}
$('btn-pause').addEventListener('click', () => setPaused(!state.paused));
$('btn-step').addEventListener('click', () => {
  if (!state.paused) setPaused(true);
  client.replay('step');
});
$('seek').addEventListener('input', () => {
  state.seeking = true;
  $('clock').textContent = `t = ${(+$('seek').value).toFixed(2)} s`;
});
$('seek').addEventListener('change', () => {
  state.seeking = false;
  seek(+$('seek').value);
});
window.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'INPUT' || state.mode !== 'replay') return;
  if (e.code === 'Space') { e.preventDefault(); setPaused(!state.paused); }
  if (e.code === 'ArrowRight') { if (!state.paused) setPaused(true); client.replay('step'); }
});

// Panels (plots, Gantt, log, header) at 10 Hz.
let lastPanels = 0, fpsFrames = 0, fpsSince = performance.now();
function refreshPanels(now) {
  const t = state.lastTime;
  for (const list of plots.values()) for (const p of list) { p.setTime(t); p.refresh(); }
  if (!$('gantt-panel').hidden) gantt.setTime(t);
  events.setTime(t);
  if (isFinite(t)) {
    const dur = state.duration > 0 ? ` / ${state.duration.toFixed(1)}` : '';
    if (!state.seeking) {
      $('clock').textContent = `t = ${t.toFixed(2)}${dur} s`;
      $('seek').value = String(t);
    }
  }
  const s = view.stats;
  $('hud-clearance').textContent = isFinite(s.clearance) ? `${(1e3 * s.clearance).toFixed(1)} mm` : '–';
  $('hud-ds').textContent = isFinite(state.ds) ? `${(1e3 * state.ds).toFixed(0)} mm` : '–';
  $('hud-caps').textContent = `${s.robotCapsules} robot · ${s.personCapsules} person`;
  if (now - fpsSince >= 1000) {
    $('fps').textContent = `${Math.round((1e3 * fpsFrames) / (now - fpsSince))} fps`;
    fpsFrames = 0;
    fpsSince = now;
  }
}

function tick(now) {
  if (state.dirtyFrame) {
    view.update(state.frame);
    state.dirtyFrame = false;
  }
  if (view.render()) {  // only when something changed: a paused view costs nothing
    ++state.frames;
    ++fpsFrames;
  }
  if (now - lastPanels >= 1e3 * PANEL_REFRESH_S) {
    lastPanels = now;
    refreshPanels(now);
  }
  requestAnimationFrame(tick);
}
requestAnimationFrame(tick);
