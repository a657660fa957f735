// The assembly cell's scheduler node dies and comes back (issue 20, docs/distribution.md), real
// time (the production paced to 8x the wall clock): `tandem node scheduler` killed with SIGKILL
// about 12 s into the cycle, a new one started 1.2 s (9.6 s of cell time) later,
// after the robot's task of then (prepare_cover, 16-21.5 s: its path slows near the person) ended. While it is gone
// nothing is dispatched: the robot finishes the task it is on and then holds (no task, path rate
// 0), the person likewise gets no new task; the new scheduler gets the cell's state, re-plans the
// rest of the cycle and dispatch resumes; the cycle completes. RUN_SERIAL: wall-time paced.
"use strict";
const { test } = require("node:test");
const assert = require("node:assert/strict");
const { spawn } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");

const BIN = process.env.TANDEM_BINARY;
const SRC = process.env.TANDEM_SOURCE_DIR;
const OUT = path.join(process.env.TANDEM_NODE_OUT || os.tmpdir(), `cell-node-faults-${process.pid}`);
const SCENARIO = path.join(SRC, "tests", "nodes", "cell-two-nodes.yaml");
const DOMAIN = "165"; // this test's own DDS domain
const PACE = 8;

function start(args, onStderr) {
  const p = spawn(BIN, args, { stdio: ["ignore", "pipe", "pipe"] });
  let stdout = "", stderr = "";
  p.stdout.on("data", (d) => (stdout += d));
  p.stderr.on("data", (d) => {
    stderr += d;
    if (onStderr) onStderr(stderr);
  });
  p.done = new Promise((resolve) => p.on("close", (code, signal) => resolve({ code, signal, stdout, stderr })));
  return p;
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
function csv(file) {
  const [head, ...rows] = fs.readFileSync(file, "utf8").trim().split("\n");
  const keys = head.split(",");
  return rows.map((r) => Object.fromEntries(r.split(",").map((v, i) => [keys[i], isNaN(Number(v)) ? v : Number(v)])));
}

test("kill the scheduler: the current task ends and the robot holds; a new one resumes dispatch", async () => {
  fs.mkdirSync(OUT, { recursive: true });
  const common = ["--domain", DOMAIN, "--seed", "1", "--wait", "20"];
  let began;
  const production = new Promise((r) => (began = r));
  const first = start(["node", "scheduler", SCENARIO, ...common], (e) => { if (/run 0/.test(e)) began(Date.now()); });
  const control = start(["node", "control", SCENARIO, ...common, "--pace", String(PACE), "--json", "--out", OUT]);
  const t0 = await production;
  await sleep(12000 / PACE);  // ~12 s into the cycle: the robot on prepare_cover, the person on insert_buttons
  const killedAt = Date.now();
  first.kill("SIGKILL");
  await first.done;
  await sleep(1200);
  const restartedAt = Date.now();
  const second = start(["node", "scheduler", SCENARIO, ...common]);
  const c = await control.done;
  const s2 = await second.done;
  assert.equal(c.code, 0, `control node exited ${c.code}: ${c.stderr}`);
  assert.equal(s2.code, 0, `second scheduler exited ${s2.code}: ${s2.stderr}`);
  assert.match(s2.stderr, /from the cell's state/);
  const result = JSON.parse(c.stdout);
  assert.equal(result.metrics.two_layer_cycles_completed, 1);
  const ev = result.node.events;
  const lost = ev.find((e) => e.lost), back = ev.find((e) => !e.lost && lost && e.t > lost.t);
  assert.ok(lost && back, `lost and back: ${JSON.stringify(ev)}`);
  const killCell = ((killedAt - t0) / 1e3) * PACE, restartCell = ((restartedAt - t0) / 1e3) * PACE;  // about
  const folder = result.run_folder;
  const tasks = csv(path.join(folder, "tasks.csv"));
  const trace = csv(path.join(folder, "trace-two_layer.csv"));
  // The robot's task at the loss ran to its end (not aborted), after the loss.
  const current = tasks.find((t) => t.worker === "ur5" && t.start_s < lost.t && t.end_s > lost.t);
  assert.ok(current, `a robot task running at the loss (t = ${lost.t})`);
  assert.equal(current.aborted, 0);
  // Nothing started while the scheduler was gone.
  const during = tasks.filter((t) => t.start_s > lost.t + 1e-3 && t.start_s < back.t - 1e-3);
  assert.deepEqual(during, [], "no dispatch while the scheduler was gone");
  // Held: no robot task and the path at rest from the end of that task until the scheduler is back.
  const held = trace.filter((r) => r.t > current.end_s + 0.05 && r.t < back.t);
  assert.ok(held.length > 5, `${held.length} trace rows held (task end ${current.end_s}, back ${back.t})`);
  for (const r of held) {
    assert.equal(r.robot_task, -1, `t = ${r.t}`);
    assert.equal(r.path_rate, 0, `t = ${r.t}`);
  }
  // Dispatch resumes: the first task started after the scheduler is back starts as soon as its
  // worker is free (the later of the return and the end of the worker's task then) + 0.5 s.
  // Which worker gets it is the new scheduler's plan: it re-plans the rest of the cycle.
  const next = tasks.filter((t) => t.start_s >= back.t - 1e-3).sort((x, y) => x.start_s - y.start_s)[0];
  assert.ok(next, `a task started after back ${back.t}`);
  const free = Math.max(back.t, ...tasks.filter((t) => t.worker === next.worker && t.end_s <= next.start_s + 1e-3).map((t) => t.end_s));
  assert.ok(next.start_s - free < 0.5, `${next.task} by ${next.worker} at ${next.start_s}, free at ${free}`);
  console.log(`kill ~${killCell.toFixed(2)} s cell → loss noticed ${lost.t.toFixed(3)} s; robot's ${current.task} ended ` +
              `${current.end_s} s, held; restart ~${restartCell.toFixed(2)} s → back ${back.t.toFixed(3)} s → ` +
              `${next.task} (${next.worker}) dispatched ${next.start_s} s; wall ${(Date.now() - t0) / 1e3} s from production's start`);
});
