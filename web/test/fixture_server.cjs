// A stand-in for `tandem serve --replay` while developing the page: the page's URLs
// (docs/live-view.md: web/ files, /vendor/three, /vendor/uplot) over HTTP and, on the same
// port, a Foxglove WebSocket server (@foxglove/ws-protocol's FoxgloveServer on ws) replaying a
// made-up 10 s run of the contract's channels at 50 Hz, with the tandem.replay control op.
// Not a test by itself (no .test.cjs); `node web/test/fixture_server.cjs [port]` runs it by hand.
'use strict';

const fs = require('node:fs');
const http = require('node:http');
const path = require('node:path');
const { FoxgloveServer } = require('@foxglove/ws-protocol');
const { WebSocketServer } = require('ws');

const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css',
  '.json': 'application/json', '.svg': 'image/svg+xml', '.png': 'image/png' };

function npmRoot() {
  for (const dir of (process.env.NODE_PATH || '').split(path.delimiter))
    if (dir && fs.existsSync(path.join(dir, 'three'))) return dir;
  return path.dirname(path.dirname(require.resolve('three')));
}

/// The file behind a page URL, or null (docs/live-view.md, "Serving the page").
function fileFor(url, webDir, nodeModules) {
  const p = decodeURIComponent(url.split('?')[0]);
  if (p.includes('..')) return null;
  if (p === '/' || p === '/index.html') return path.join(webDir, 'index.html');
  const vendor = p.match(/^\/vendor\/(three|uplot)\/(.+)$/);
  if (vendor) return path.join(nodeModules, vendor[1], vendor[2]);
  if (/^\/[\w.-]+\.(js|css)$/.test(p)) return path.join(webDir, p.slice(1));
  return null;
}

// A made-up cell: a 3-link arm sweeping about z and a person of 12 capsules at x = 0.8 m,
// leaning in and out; distances are the capsules' true surface distances.
function syntheticFrame(t, segDist) {
  const yaw = 0.9 * Math.sin(0.6 * t);
  const c = Math.cos(yaw), s = Math.sin(yaw);
  const at = (r, z) => [r * c, r * s, z];
  const robot = [
    { name: 'base', a: [0, 0, 0.05], b: [0, 0, 0.35], radius: 0.08 },
    { name: 'upper_arm', a: at(0, 0.4), b: at(0.42, 0.55), radius: 0.06 },
    { name: 'forearm', a: at(0.42, 0.55), b: at(0.62, 0.32), radius: 0.05 },
  ];
  const lean = 0.15 * (1 + Math.sin(0.8 * t));
  const px = 0.85 - lean, hx = px - 0.05;
  const part = (name, a, b, radius) => ({ name, a, b, radius, valid: true });
  const person = [
    part('torso', [px + 0.05, 0, 0.95], [px, 0, 1.4], 0.16),
    part('head', [px, 0, 1.55], [px, 0, 1.62], 0.11),
    part('upper_arm_l', [px, 0.2, 1.38], [hx, 0.25, 1.12], 0.05),
    part('forearm_l', [hx, 0.25, 1.12], [hx - 0.1, 0.2, 0.9], 0.045),
    part('hand_l', [hx - 0.1, 0.2, 0.9], [hx - 0.15, 0.18, 0.84], 0.05),
    part('upper_arm_r', [px, -0.2, 1.38], [hx - 0.1, -0.22, 1.15], 0.05),
    part('forearm_r', [hx - 0.1, -0.22, 1.15], [hx - 0.3, -0.1, 0.95], 0.045),
    part('hand_r', [hx - 0.3, -0.1, 0.95], [hx - 0.37, -0.06, 0.9], 0.05),
    part('thigh_l', [px + 0.05, 0.1, 0.95], [px + 0.05, 0.1, 0.5], 0.08),
    part('shin_l', [px + 0.05, 0.1, 0.5], [px + 0.05, 0.1, 0.08], 0.06),
    part('thigh_r', [px + 0.05, -0.1, 0.95], [px + 0.05, -0.1, 0.5], 0.08),
    part('shin_r', [px + 0.05, -0.1, 0.5], [px + 0.05, -0.1, 0.08], 0.06),
  ];
  let best = { distance: Infinity };
  for (const r of robot)
    for (const p of person) {
      const d = segDist(r.a, r.b, p.a, p.b) - r.radius - p.radius;
      if (d < best.distance) {
        const mid = (u) => [(u.a[0] + u.b[0]) / 2, (u.a[1] + u.b[1]) / 2, (u.a[2] + u.b[2]) / 2];
        best = { robot: mid(r), person: mid(p), distance: d };
      }
    }
  return { t, robot, people: [person], closest: best, d_s: 0.15 };
}

/// Starts the fixture on 127.0.0.1:port (0: a free port). Resolves to { port, close }.
function startFixture({ port = 0, webDir, duration = 10 } = {}) {
  webDir = webDir || path.join(__dirname, '..');
  const nodeModules = npmRoot();
  require(path.join(webDir, 'scene3d.js'));  // only for its segmentDistance
  const segDist = globalThis.TandemScene3D.segmentDistance;

  const httpServer = http.createServer((req, res) => {
    const file = fileFor(req.url, webDir, nodeModules);
    if (!file || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
      res.writeHead(404).end('not found');
      return;
    }
    res.writeHead(200, { 'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream' });
    fs.createReadStream(file).pipe(res);
  });
  const fox = new FoxgloveServer({
    name: 'tandem fixture',
    metadata: { 'tandem.mode': 'replay', 'tandem.duration_s': String(duration),
                'tandem.scenario': 'fixture' },
  });
  fox.on('error', (e) => {
    if (!/tandem\.replay/.test(String(e.message))) console.error('fixture:', e);
  });
  const schema = (title) => JSON.stringify({ title, type: 'object' });
  const ch = {};
  for (const [topic, name] of [['/capsules', 'tandem.Capsules'], ['/plot/safety', 'tandem.SafetyPlot'],
    ['/schedule', 'tandem.Schedule'], ['/events', 'tandem.Event'], ['/scene', 'foxglove.SceneUpdate']])
    ch[topic] = fox.addChannel({ topic, encoding: 'json', schemaName: name, schema: schema(name) });

  const dt = 0.02, n = Math.round(duration / dt);
  const frames = [];
  for (let i = 0; i < n; ++i) frames.push(syntheticFrame(i * dt, segDist));
  const nominal = [];
  for (let k = 0; k <= 100; ++k) {
    const yaw = -0.9 + 1.8 * (k / 100);
    nominal.push({ x: 0.62 * Math.cos(yaw), y: 0.62 * Math.sin(yaw), z: 0.32 });
  }
  const send = (topic, t, msg) =>
    fox.sendMessage(ch[topic], BigInt(Math.round(t * 1e9)), new TextEncoder().encode(JSON.stringify(msg)));

  let i = 0, paused = false;
  const executed = [];
  function emit() {
    if (i >= n) return;
    const f = frames[i], t = f.t;
    send('/capsules', t, f);
    send('/plot/safety', t, { t, clearance_m: f.closest.distance, clearance_mujoco_m: f.closest.distance + 0.004,
      d_s_m: 0.15, rate: f.closest.distance < 0.3 ? f.closest.distance / 0.3 : 1, mode: 0 });
    const tip = f.robot[2].b;
    executed.push({ x: tip[0], y: tip[1], z: tip[2] });
    if (i % 5 === 0)
      send('/scene', t, { deletions: [], entities: [
        { id: 'path/nominal', frame_id: 'world', lines: [{ type: 0, points: nominal, thickness: 1 }] },
        { id: 'path/executed', frame_id: 'world', lines: [{ type: 0, points: executed.slice(-400), thickness: 1 }] }] });
    if (i % 100 === 0) {
      send('/events', t, { t, kind: 'cycle', text: `path cycle ${i / 100} starts` });
      send('/schedule', t, { t, tasks: [
        { id: 'pick', worker: 'robot', start: 0, end: 3, predicted_end: 3.2 },
        { id: 'place', worker: 'robot', start: 3, end: 6, predicted_end: 5.8 + 0.02 * i / 100 },
        { id: 'inspect', worker: 'person', start: 1, end: 5, predicted_end: 5.6 },
        { id: 'screw', worker: 'person', start: 5.5, end: 9, predicted_end: 9.4 }] });
    }
    ++i;
  }
  const timer = setInterval(() => { if (!paused) emit(); }, 1e3 * dt);

  const wss = new WebSocketServer({ server: httpServer, handleProtocols: (p) => fox.handleProtocols(p) });
  wss.on('connection', (conn, req) => {
    fox.handleConnection(conn, `${req.socket.remoteAddress}:${req.socket.remotePort}`);
    conn.on('message', (data, isBinary) => {
      if (isBinary) return;
      let m;
      try { m = JSON.parse(data); } catch { return; }
      if (m.op !== 'tandem.replay') return;
      if (m.action === 'pause') paused = true;
      else if (m.action === 'resume') paused = false;
      else if (m.action === 'step') emit();
      else if (m.action === 'seek') {
        i = Math.max(0, Math.min(n - 1, Math.round(m.time / dt)));
        executed.length = 0;
        if (paused) emit();
      }
    });
  });
  return new Promise((resolve) => {
    httpServer.listen(port, '127.0.0.1', () => resolve({
      port: httpServer.address().port,
      frames,
      close: () => new Promise((done) => { clearInterval(timer); wss.close(); httpServer.close(done); }),
    }));
  });
}

module.exports = { startFixture, fileFor };

if (require.main === module) {
  startFixture({ port: Number(process.argv[2] || 8765) }).then(({ port }) =>
    console.log(`fixture on http://127.0.0.1:${port}/`));
}
