// Liveliness faults of the two-process safety cell (issue 20), in real time: `tandem node
// tracking` is killed with SIGKILL while the person walks up and reaches; the control node must
// treat the person as unknown (the tracking node's lease runs out, or its newest capsules are
// older than the fusion's camera timeout) and the robot's tip must be below 1 cm/s within the
// fusion timeout + 0.2 s of the kill; a new tracking node (it picks up at the cell's clock)
// makes the person known again and the path's progress rises again. About 8 s of wall time
// (6 s of cell time paced to the wall clock), so ctest runs it alone (RUN_SERIAL). `tandem node
// monitor` watches the run and must see the killed node's writers go and the new ones come.
"use strict";
const { test } = require("node:test");
const assert = require("node:assert/strict");
const { spawn } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");

const BIN = process.env.TANDEM_BINARY;
const SRC = process.env.TANDEM_SOURCE_DIR;
const OUT = path.join(process.env.TANDEM_NODE_OUT || os.tmpdir(), `node-faults-${process.pid}`);
const SCENARIO = path.join(SRC, "tests", "nodes", "safety-node-faults.yaml");
const DOMAIN = "161"; // this test's own DDS domain
const FUSION_TIMEOUT = 0.3; // s, the scenario's fusion camera_timeout (the default)
const KILL_AT = 2.0; // s of cell time: the person walks up (arrives ~2 s) and reaches (~2.4-3.5 s)
const RESTART_AT = 3.5;

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
// A bound that must not keep the test's process alive once the race is decided.
const timeout = (ms) => new Promise((r) => setTimeout(r, ms).unref());

/// A process with its output collected; `line(re)` resolves at the first stderr line matching.
function start(args) {
  const p = spawn(BIN, args, { stdio: ["ignore", "pipe", "pipe"] });
  const out = { stdout: "", stderr: "", code: null };
  const waiters = [];
  p.stdout.on("data", (d) => (out.stdout += d));
  p.stderr.on("data", (d) => {
    out.stderr += d;
    for (const w of waiters) if (w.re.test(out.stderr)) w.resolve();
  });
  out.done = new Promise((resolve) => p.on("close", (code) => { out.code = code; resolve(code); }));
  out.line = (re) => new Promise((resolve) => { if (re.test(out.stderr)) resolve(); else waiters.push({ re, resolve }); });
  out.proc = p;
  return out;
}

function readTrace(file) {
  const [head, ...rows] = fs.readFileSync(file, "utf8").trim().split("\n");
  const cols = head.split(",");
  const at = (name) => cols.indexOf(name);
  return rows.map((r) => {
    const v = r.split(",").map(Number);
    return { t: v[at("t")], x: v[at("tip_x")], y: v[at("tip_y")], z: v[at("tip_z")], cycles: v[at("cycles")] };
  });
}

test("kill -9 the tracking node: the robot stops within the fusion timeout + 0.2 s and resumes when it returns", async () => {
  fs.mkdirSync(OUT, { recursive: true });
  const common = ["--domain", DOMAIN, "--lease", "0.3", "--wait", "20"];
  const t0 = Date.now();
  // The monitor node watches the whole run: one JSON line per second.
  const monitor = start(["node", "monitor", "--domain", DOMAIN, "--seconds", "30", "--json"]);
  let tracking = start(["node", "tracking", SCENARIO, ...common]);
  const control = start(["node", "control", SCENARIO, ...common, "--json", "--out", OUT]);
  try {
    // The tracking node's first line comes with the control node's first rt/clock: the run's start.
    await Promise.race([tracking.line(/following rt\/clock/), timeout(20000)]);
    const started = Date.now();
    await sleep(KILL_AT * 1000);
    tracking.proc.kill("SIGKILL");
    await tracking.done;
    await sleep((RESTART_AT - KILL_AT) * 1000);
    tracking = start(["node", "tracking", SCENARIO, ...common]);
    await control.done;
    tracking.proc.kill("SIGTERM"); // it would exit 2 s after the clock stops; no need to wait
    monitor.proc.kill("SIGTERM");
    await tracking.done;
    await monitor.done;
    console.log(`wall: ${(Date.now() - t0) / 1e3} s in all, ${(Date.now() - started) / 1e3} s from the run's start`);
  } finally {
    for (const p of [tracking, control, monitor]) if (p.code === null) p.proc.kill("SIGKILL");
  }
  assert.ok(control.code === 0 || control.code === 1, `control node exited ${control.code}: ${control.stderr}`);
  const result = JSON.parse(control.stdout);
  const events = result.node.events;
  // Cell time runs with the wall clock from the tracking node's first line, so the kill's loss
  // is the first one after KILL_AT (a loss before it, e.g. a stall of the loaded machine, is
  // not the kill's).
  const lost = events.find((e) => e.lost && e.last_stamp !== null && e.last_stamp > KILL_AT - 0.2);
  assert.ok(lost, `no loss of the tracking node in ${JSON.stringify(events)}`);
  const back = events.find((e) => !e.lost && e.t > lost.t);
  assert.ok(back, `the person never known again: ${JSON.stringify(events)}`);
  // The kill came after the newest capsules the control node had then: their stamp is the
  // earliest the kill can have been (cell time), so the bound below is, if anything, strict.
  const killed = lost.last_stamp;
  const trace = readTrace(path.join(result.run_folder, "trace-cbf.csv"));
  const speed = [];
  for (let i = 1; i < trace.length; i++) {
    const a = trace[i - 1], b = trace[i];
    speed.push({ t: b.t, v: Math.hypot(b.x - a.x, b.y - a.y, b.z - a.z) / (b.t - a.t) });
  }
  const deadline = killed + FUSION_TIMEOUT + 0.2;
  const held = speed.filter((s) => s.t >= deadline && s.t <= back.t);
  assert.ok(held.length > 10, `too few trace rows between ${deadline} s and ${back.t} s`);
  const fastest = Math.max(...held.map((s) => s.v));
  assert.ok(fastest < 0.01, `tip at ${fastest.toFixed(4)} m/s after ${deadline.toFixed(3)} s (killed ~${killed.toFixed(3)} s)`);
  // Stop latency: from the kill to the first trace row from which the tip stays below 1 cm/s.
  let stoppedAt = null;
  for (const s of speed.filter((x) => x.t > killed && x.t <= back.t)) {
    if (s.v >= 0.01) stoppedAt = null;
    else if (stoppedAt === null) stoppedAt = s.t;
  }
  const moving = speed.filter((s) => s.t > killed - 0.5 && s.t <= killed);
  // Resumed: the path's progress rises after the person is known again.
  const cyclesAt = (t) => trace.reduce((c, r) => (r.t <= t ? r.cycles : c), 0);
  const last = trace[trace.length - 1];
  assert.ok(last.cycles > cyclesAt(back.t) + 0.01,
            `progress ${cyclesAt(back.t).toFixed(3)} at ${back.t.toFixed(3)} s, ${last.cycles.toFixed(3)} at the end`);
  // The monitor saw the streams, the killed node's writers drop out and the new one's come.
  const status = monitor.stdout.trim().split("\n").filter((l) => l).map((l) => JSON.parse(l));
  assert.ok(Math.max(...status.map((x) => x.capsules_per_s)) > 50, monitor.stdout);
  const gone = status.findIndex((x) => x.cell_time_s !== null && x.capsules_writers_alive === 0);
  assert.ok(gone >= 0, `the monitor never saw the tracking node's writers gone:\n${monitor.stdout}`);
  assert.ok(status.slice(gone).some((x) => x.capsules_writers_alive === 1), monitor.stdout);
  console.log(status.map((x) => `monitor ${x.wall_s.toFixed(1)} s: cell ${x.cell_time_s} capsules ${x.capsules_per_s}/s alive ${x.capsules_writers_alive} known ${x.person_known}`).join("\n"));
  console.log(`killed ~${killed.toFixed(3)} s (cell), lost at ${lost.t.toFixed(3)} s (writers alive: ${lost.writers_alive}; ` +
              `liveliness lost ${result.node.liveliness_lost}), ` +
              `tip below 1 cm/s from ${stoppedAt === null ? "never" : stoppedAt.toFixed(3)} s ` +
              `(${stoppedAt === null ? "-" : (stoppedAt - killed).toFixed(3)} s after the kill; max speed in the 0.5 s before ` +
              `${Math.max(...moving.map((s) => s.v)).toFixed(3)} m/s), known again at ${back.t.toFixed(3)} s, ` +
              `progress ${cyclesAt(back.t).toFixed(3)} -> ${last.cycles.toFixed(3)}`);
});
