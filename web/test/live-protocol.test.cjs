// The live server (`tandem serve --replay`) against the Foxglove ecosystem's own client:
// @foxglove/ws-protocol's FoxgloveClient over the `ws` package. The run folder is written here
// with @mcap/core's McapWriter (so our MCAP reader is checked against theirs too). Last, a live
// run (`tandem run scenarios/demo.yaml --live`): what a client gets equals the run's signals.csv.
"use strict";
const { test, before, after } = require("node:test");
const assert = require("node:assert/strict");
const { spawn, spawnSync } = require("node:child_process");
const fs = require("node:fs");
const net = require("node:net");
const os = require("node:os");
const path = require("node:path");
const readline = require("node:readline");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const { McapWriter, TempBuffer } = require("@mcap/core");

const BIN = process.env.TANDEM_BINARY;
const OUT = path.join(process.env.TANDEM_NODE_OUT || os.tmpdir(), `live-protocol-${process.pid}`);

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/// A run folder: run.mcap with /plot/safety at 50 Hz and /events at 1 Hz over 2 s, summary.json.
async function makeRunFolder(dir) {
  fs.mkdirSync(dir, { recursive: true });
  const buf = new TempBuffer();
  const w = new McapWriter({ writable: buf, startChannelId: 1, chunkSize: 4096 });
  await w.start({ profile: "", library: "live-protocol.test" });
  const schema = (name, props) =>
    w.registerSchema({
      name,
      encoding: "jsonschema",
      data: new TextEncoder().encode(JSON.stringify({ type: "object", properties: props })),
    });
  const plotSchema = await schema("tandem.SafetyPlot", { t: { type: "number" } });
  const eventSchema = await schema("tandem.Event", { t: { type: "number" } });
  const plot = await w.registerChannel({ topic: "/plot/safety", messageEncoding: "json", schemaId: plotSchema, metadata: new Map() });
  const events = await w.registerChannel({ topic: "/events", messageEncoding: "json", schemaId: eventSchema, metadata: new Map() });
  const enc = (o) => new TextEncoder().encode(JSON.stringify(o));
  let seq = 0;
  for (let i = 0; i <= 100; i++) {
    const t = i * 0.02;
    const ns = BigInt(i) * 20000000n;
    await w.addMessage({ channelId: plot, sequence: seq++, logTime: ns, publishTime: ns, data: enc({ t, clearance_m: 1 - t / 4, d_s_m: 0.2, rate: 1, mode: 0 }) });
    if (i % 50 === 0)
      await w.addMessage({ channelId: events, sequence: seq++, logTime: ns, publishTime: ns, data: enc({ t, kind: "tick", text: `t=${t}` }) });
  }
  await w.addMetadata({ name: "tandem", metadata: new Map([["scenario", "live-protocol-test"]]) });
  await w.end();
  fs.writeFileSync(path.join(dir, "run.mcap"), buf.get());
  fs.writeFileSync(path.join(dir, "summary.json"), JSON.stringify({ scenario: "live-protocol-test", passed: true }));
}

/// `tandem serve --replay dir --port 0 --json`: resolves with the port (first line); stop()
/// sends SIGTERM and resolves with the counters (last line).
function serve(dir, extra = []) {
  const proc = spawn(BIN, ["serve", "--replay", dir, "--port", "0", "--json", ...extra], { stdio: ["ignore", "pipe", "pipe"] });
  const lines = [];
  let stderr = "";
  proc.stderr.on("data", (d) => (stderr += d));
  const rl = readline.createInterface({ input: proc.stdout });
  const exited = new Promise((r) => proc.on("exit", (code) => r(code)));
  const first = new Promise((resolve, reject) => {
    rl.on("line", (l) => {
      lines.push(l);
      if (lines.length === 1) resolve(JSON.parse(l));
    });
    proc.on("exit", (code) => reject(new Error(`serve exited ${code}: ${stderr}`)));
  });
  return first.then((info) => ({
    port: info.port,
    url: info.url,
    async stop() {
      proc.kill("SIGTERM");
      const code = await exited;
      assert.equal(code, 0, stderr);
      return JSON.parse(lines[lines.length - 1]);
    },
  }));
}

/// A FoxgloveClient that has had serverInfo and the advertisements.
function connect(port) {
  const ws = new WebSocket(`ws://127.0.0.1:${port}/`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const state = { client, ws, info: null, channels: [], statuses: [], messages: [], closed: null };
  client.on("status", (s) => state.statuses.push(s));
  client.on("message", (m) => state.messages.push({ sub: m.subscriptionId, t: m.timestamp, data: new TextDecoder().decode(m.data) }));
  client.on("close", (e) => (state.closed = e));
  client.on("error", () => {});
  return new Promise((resolve, reject) => {
    client.on("serverInfo", (i) => (state.info = i));
    client.on("advertise", (chs) => {
      state.channels.push(...chs);
      if (state.info) resolve(state);
    });
    setTimeout(() => reject(new Error("no serverInfo/advertise within 5 s")), 5000);
  });
}

async function until(f, ms = 5000) {
  const t0 = Date.now();
  while (!f()) {
    if (Date.now() - t0 > ms) return false;
    await sleep(10);
  }
  return true;
}

const topic = (s, name) => s.channels.find((c) => c.topic === name);

let runDir, server;
before(async () => {
  fs.rmSync(OUT, { recursive: true, force: true });
  runDir = path.join(OUT, "run");
  await makeRunFolder(runDir);
  // A secret beside the run folder that no request may reach.
  fs.writeFileSync(path.join(OUT, "secret.txt"), "secret");
  server = await serve(runDir, ["--speed", "4", "--loop"]);
});

let counters;
after(async () => {
  if (server) counters = await server.stop();
});

test("serverInfo, advertisements, subscribe, messages, unsubscribe", async () => {
  const s = await connect(server.port);
  assert.equal(s.ws.protocol, "foxglove.websocket.v1");
  assert.equal(s.info.name, "tandem");
  assert.ok(Array.isArray(s.info.capabilities));
  assert.equal(s.info.metadata["tandem.mode"], "replay");
  assert.equal(s.info.metadata["tandem.scenario"], "live-protocol-test");
  assert.equal(Number(s.info.metadata["tandem.duration_s"]), 2);
  assert.deepEqual(s.channels.map((c) => c.topic).sort(), ["/events", "/plot/safety"]);
  for (const c of s.channels) {
    assert.equal(c.encoding, "json");
    assert.equal(c.schemaEncoding, "jsonschema");
    assert.equal(JSON.parse(c.schema).type, "object");
  }
  const plot = s.client.subscribe(topic(s, "/plot/safety").id);
  const ev = s.client.subscribe(topic(s, "/events").id);
  assert.ok(await until(() => s.messages.filter((m) => m.sub === plot).length >= 20), "20 plot messages");
  const plotMsgs = s.messages.filter((m) => m.sub === plot).slice(0, 20);
  for (let i = 1; i < plotMsgs.length; i++) assert.ok(plotMsgs[i].t > plotMsgs[i - 1].t, "timestamps increase");
  const first = JSON.parse(plotMsgs[0].data);
  assert.equal(typeof first.clearance_m, "number");
  assert.equal(BigInt(Math.round(first.t * 1e9)), plotMsgs[0].t);
  s.client.unsubscribe(plot);
  await sleep(150); // what was already on the way
  const before = s.messages.filter((m) => m.sub === plot).length;
  const eventsBefore = s.messages.filter((m) => m.sub === ev).length;
  await sleep(700); // 2.8 s of cell time at 4x: more than a loop of events
  assert.equal(s.messages.filter((m) => m.sub === plot).length, before, "nothing after unsubscribe");
  assert.ok(s.messages.filter((m) => m.sub === ev).length > eventsBefore, "the other subscription goes on");
  s.client.close();
});

test("three clients at once each get the stream", async () => {
  const clients = await Promise.all([connect(server.port), connect(server.port), connect(server.port)]);
  const subs = clients.map((s) => s.client.subscribe(topic(s, "/plot/safety").id));
  for (let k = 0; k < 3; k++)
    assert.ok(await until(() => clients[k].messages.filter((m) => m.sub === subs[k]).length >= 10), `client ${k}`);
  for (const s of clients) s.client.close();
});

test("malformed and unknown messages are ignored with a status; the connection stays", async () => {
  const s = await connect(server.port);
  s.ws.send("not json at all");
  s.ws.send(JSON.stringify({ op: "frobnicate" }));
  s.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 5, channelId: 999 }] }));
  s.ws.send(JSON.stringify({ op: "subscribe", subscriptions: "nope" }));
  assert.ok(await until(() => s.statuses.length >= 4), "four status messages");
  assert.ok(s.statuses.every((st) => st.level === 1 && typeof st.message === "string"));
  const sub = s.client.subscribe(topic(s, "/plot/safety").id);
  assert.ok(await until(() => s.messages.some((m) => m.sub === sub)), "still served");
  assert.equal(s.closed, null);
  s.client.close();
});

test("a client frame over 1 MB closes that client only", async () => {
  const big = await connect(server.port);
  const other = await connect(server.port);
  const sub = other.client.subscribe(topic(other, "/plot/safety").id);
  big.ws.send("x".repeat((1 << 20) + 1));
  assert.ok(await until(() => big.closed !== null), "the big one is closed");
  // 1009 (message too big) when the close frame arrives first; 1006 when the server's socket
  // closed with the rest of the 1 MB frame unread and the kernel's reset overtook the close frame
  // (seen once in a clean-clone CI run). Either way it is this client, and the server counted it
  // as oversized (the counters test below: oversized_closed = 1).
  assert.ok([1009, 1006].includes(big.closed.code), `close code ${big.closed.code}`);
  const n = other.messages.length;
  assert.ok(await until(() => other.messages.filter((m) => m.sub === sub).length > n + 5), "the other goes on");
  assert.equal(other.closed, null);
  other.client.close();
});

/// A raw HTTP/1.1 GET (no client-side normalisation of the path); resolves with the status code.
function rawGet(port, target) {
  return new Promise((resolve, reject) => {
    const sock = net.connect(port, "127.0.0.1", () =>
      sock.write(`GET ${target} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n`));
    let data = "";
    sock.on("data", (d) => (data += d.toString("latin1")));
    sock.on("end", () => resolve({ status: Number(data.split(" ")[1]), head: data.split("\r\n\r\n")[0] }));
    sock.on("error", reject);
  });
}

test("HTTP serves the run folder and refuses traversal with 404", async () => {
  const ok = await rawGet(server.port, "/run/summary.json");
  assert.equal(ok.status, 200);
  assert.match(ok.head, /Content-Type: application\/json/i);
  assert.equal((await rawGet(server.port, "/run/run.mcap")).status, 200);
  fs.symlinkSync(path.join(OUT, "secret.txt"), path.join(runDir, "link.txt"));
  for (const t of ["/run/../secret.txt", "/run/%2e%2e/secret.txt", "/run/%2E%2e%2fsecret.txt", "/../secret.txt",
    "/run/..%5csecret.txt", "/run/link.txt", `/run/${path.join(OUT, "secret.txt")}`, "/run//etc/passwd",
    "/%2e%2e/%2e%2e/%2e%2e/etc/passwd", "/run/%252e%252e/secret.txt", "/etc/passwd", "http://127.0.0.1/etc/passwd"])
    assert.equal((await rawGet(server.port, t)).status, 404, t);
});

test("a folder that is not a run folder: exit 2 with one line", () => {
  const empty = path.join(OUT, "not-a-run");
  fs.mkdirSync(empty, { recursive: true });
  for (const dir of [empty, path.join(OUT, "missing")]) {
    const r = spawnSync(BIN, ["serve", "--replay", dir, "--port", "0"], { encoding: "utf8", timeout: 10000 });
    assert.equal(r.status, 2, r.stderr);
    assert.equal(r.stderr.trim().split("\n").length, 1, r.stderr);
    assert.match(r.stderr, /--replay/);
  }
});

test("the counters on exit", async () => {
  counters = await server.stop();
  server = null;
  const c = counters.server;
  assert.ok(c.malformed >= 2, JSON.stringify(c)); // not JSON; subscriptions not an array
  assert.ok(c.unknown_ops >= 1);
  assert.ok(c.unknown_channels >= 1);
  assert.equal(c.oversized_closed, 1);
  assert.ok(c.http_not_found >= 12);
  assert.ok(c.clients_accepted >= 7);
});

test("tandem run <demo> --live: a signals run streams its robot and its signals while it runs", async () => {
  const SRC = process.env.TANDEM_SOURCE_DIR;
  const out = path.join(OUT, "demo-live");
  const proc = spawn(BIN, ["run", path.join(SRC, "scenarios/demo.yaml"), "--live", "--port", "0", "--json",
                           "--live-wait", "1", "--duration", "4", "--out", out], { stdio: ["ignore", "pipe", "inherit"] });
  const lines = [];
  const exited = new Promise((r) => proc.on("exit", (code) => r(code)));
  const rl = readline.createInterface({ input: proc.stdout });
  const first = new Promise((resolve, reject) => {
    rl.on("line", (l) => { lines.push(l); if (lines.length === 1) resolve(JSON.parse(l)); });
    proc.on("exit", (code) => reject(new Error(`tandem run --live exited ${code} before listening`)));
  });
  const { port } = await first;
  const ws = new WebSocket(`ws://127.0.0.1:${port}/`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  client.on("error", () => {});
  const topicOf = new Map();
  const got = new Map();
  // Subscribe to every channel as it is advertised (/plot/signals comes when the run starts).
  client.on("advertise", (chs) => { for (const ch of chs) topicOf.set(client.subscribe(ch.id), ch.topic); });
  client.on("message", (m) => {
    const t = topicOf.get(m.subscriptionId);
    if (!got.has(t)) got.set(t, []);
    got.get(t).push(JSON.parse(new TextDecoder().decode(m.data)));
  });
  const code = await exited;
  ws.close();
  assert.ok(code === 0 || code === 1, `tandem run exited ${code}`);
  const runFolder = JSON.parse(lines.find((l) => l.includes("run_folder"))).run_folder;
  const [head, ...rows] = fs.readFileSync(path.join(runFolder, "signals.csv"), "utf8").trim().split("\n");
  const names = head.split(",");
  const byTime = new Map(rows.map((r) => { const v = r.split(","); return [Number(v[0]).toFixed(6), v]; }));
  // /plot/signals: 50 Hz rows equal to signals.csv; at most the first few missed before the
  // subscription to the late advertisement arrived.
  const signals = got.get("/plot/signals") || [];
  assert.ok(signals.length >= 190 && signals.length <= 201, `${signals.length} /plot/signals messages in 4 s`);
  for (const m of signals) {
    const row = byTime.get(m.t.toFixed(6));
    assert.ok(row, `a signals.csv row at ${m.t}`);
    for (const n of ["tcp_x", "q_1", "arm_stiffness"]) {
      const want = Number(row[names.indexOf(n)]);
      assert.ok(Math.abs(m[n] - want) <= 1e-9 * Math.max(1, Math.abs(want)), `${n} at ${m.t}: ${m[n]} vs ${want}`);
    }
  }
  // The robot's link capsules at 50 Hz.
  const scene = got.get("/scene") || [];
  assert.ok(scene.length >= 195, `${scene.length} /scene frames`);
  assert.ok(scene.every((f) => f.entities.some((e) => e.id === "robot" && e.cylinders.length >= 6)));
  assert.ok((got.get("/capsules") || []).length >= 195);
});
