// The assembly cell as two processes on DDS (issue 20): `tandem node scheduler` (layers 1 and 2:
// dispatch, OE-DTW, the budgeted re-plans) and `tandem node control --lockstep` (the cell: robot,
// person, tracking, safety, prediction, task execution) give the in-process run's summary.json,
// field for field as printed, but the wall-clock fields (tests/golden/compare.cmake's keys), and
// its tasks.csv, cycles.csv and trace byte for byte; replans.csv but its wall-time column.
// tests/nodes/cell-two-nodes.yaml: cell-assembly-short with one cycle of layer 1 + 2.
"use strict";
const { test } = require("node:test");
const assert = require("node:assert/strict");
const { spawn, spawnSync } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");

const BIN = process.env.TANDEM_BINARY;
const SRC = process.env.TANDEM_SOURCE_DIR;
const OUT = path.join(process.env.TANDEM_NODE_OUT || os.tmpdir(), `cell-nodes-${process.pid}`);
const SCENARIO = path.join(SRC, "tests", "nodes", "cell-two-nodes.yaml");
const DOMAIN = "164"; // this test's own DDS domain

function run(args) {
  return new Promise((resolve) => {
    const p = spawn(BIN, args, { stdio: ["ignore", "pipe", "pipe"] });
    let stdout = "", stderr = "";
    p.stdout.on("data", (d) => (stdout += d));
    p.stderr.on("data", (d) => (stderr += d));
    p.on("close", (code) => resolve({ code, stdout, stderr }));
  });
}

const WALL = ['"wall_time_s":', '"real_time_factor":', '"run_folder":', '"plan_solve_time_s":',
              '"replan_wall_p50_ms":', '"replan_wall_p95_ms":'];
function summaryLines(folder) {
  return fs.readFileSync(path.join(folder, "summary.json"), "utf8").split("\n")
    .filter((l) => !WALL.some((k) => l.includes(k))).map((l) => l.replace(/,$/, ""));
}
const read = (folder, f) => fs.readFileSync(path.join(folder, f), "utf8");
// replans.csv without wall_ms (the re-plan's wall time, column 4)
const replans = (folder) => read(folder, "replans.csv").trim().split("\n")
  .map((l) => l.split(",").filter((_, i) => i !== 3).join(","));

test("control + scheduler nodes in lock-step give the in-process run, seed for seed", async () => {
  fs.mkdirSync(OUT, { recursive: true });
  const t0 = Date.now();
  const common = ["--lockstep", "--domain", DOMAIN, "--seed", "1", "--wait", "20"];
  // The in-process run first: beside it the lock-step nodes' wake-ups wait for a core (the
  // nodes took 10.7 s so, 5.2 s alone).
  const inproc = await run(["run", SCENARIO, "--seed", "1", "--json", "--out", path.join(OUT, "in-process")]);
  const t1 = Date.now();
  const [sched, control] = await Promise.all([
    run(["node", "scheduler", SCENARIO, ...common]),
    run(["node", "control", SCENARIO, ...common, "--json", "--out", path.join(OUT, "nodes")]),
  ]);
  const t2 = Date.now();
  assert.equal(inproc.code, 0, `tandem run exited ${inproc.code}: ${inproc.stderr}`);
  assert.equal(control.code, 0, `control node exited ${control.code}: ${control.stderr}`);
  assert.equal(sched.code, 0, `scheduler node exited ${sched.code}: ${sched.stderr}`);
  const a = JSON.parse(inproc.stdout).run_folder, result = JSON.parse(control.stdout), b = result.run_folder;
  assert.ok(result.node.exchanges > 1000, `${result.node.exchanges} exchanges`);
  assert.match(sched.stderr, new RegExp(`lock-step done, ${result.node.exchanges} answers, 0 write errors`));
  const expected = summaryLines(a), actual = summaryLines(b);
  assert.ok(expected.length > 30, "the in-process summary has its metrics");
  assert.ok(JSON.parse(read(a, "summary.json")).metrics.two_layer_replans >= 1, "a re-plan crossed the wire");
  assert.deepEqual(actual, expected);
  for (const f of ["tasks.csv", "cycles.csv", "trace-two_layer.csv"]) assert.equal(read(b, f), read(a, f), f);
  assert.deepEqual(replans(b), replans(a));
  console.log(`in-process ${(t1 - t0) / 1e3} s, two nodes ${(t2 - t1) / 1e3} s wall; ${result.node.exchanges} exchanges, ` +
              `answer wait mean ${result.node.answer_wait_mean_ms.toFixed(3)} ms, max ${result.node.answer_wait_max_ms.toFixed(1)} ms`);
});

test("bad input: a scheduler for a safety scenario, a pace of 0: exit 2 with one line", () => {
  const cases = [
    [["node", "scheduler", path.join(SRC, "tests", "nodes", "safety-two-nodes.yaml"), "--lockstep"], /type.*cell_assembly/],
    [["node", "control", SCENARIO, "--pace", "0"], /--pace/],
  ];
  for (const [args, re] of cases) {
    const r = spawnSync(BIN, [...args, "--domain", DOMAIN], { encoding: "utf8" });
    assert.equal(r.status, 2, `${args.join(" ")}: ${r.stderr}`);
    assert.match(r.stderr, /^error: /);
    assert.match(r.stderr, re);
    assert.equal(r.stderr.trim().split("\n").length, 1, r.stderr);
  }
});
