// The safety cell as two processes on DDS (issue 20): `tandem node tracking` (person, cameras,
// fusion, body capsules) and `tandem node control --lockstep` (robot, path, safety layer, ground
// truth) give the in-process run's summary.json, field for field as printed (the run is
// deterministic, so equal text means bit-identical doubles); only the wall-clock fields and the
// folder differ (the golden tests' rule, tests/golden/compare.cmake). A trimmed scenario: one
// person who reaches within 4 s, CBF and SSM (SSM also takes the true-radii capsules).
"use strict";
const { test } = require("node:test");
const assert = require("node:assert/strict");
const { spawn, spawnSync } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");

const BIN = process.env.TANDEM_BINARY;
const SRC = process.env.TANDEM_SOURCE_DIR;
const OUT = path.join(process.env.TANDEM_NODE_OUT || os.tmpdir(), `nodes-${process.pid}`);
const SCENARIO = path.join(SRC, "tests", "nodes", "safety-two-nodes.yaml");
const DOMAIN = "160"; // this test's own DDS domain (the runtime's tests use 120..141)

/// Runs a command to its end: {code, stdout, stderr}.
function run(args) {
  return new Promise((resolve) => {
    const p = spawn(BIN, args, { stdio: ["ignore", "pipe", "pipe"] });
    let stdout = "", stderr = "";
    p.stdout.on("data", (d) => (stdout += d));
    p.stderr.on("data", (d) => (stderr += d));
    p.on("close", (code) => resolve({ code, stdout, stderr }));
  });
}

/// summary.json's lines without the wall-clock ones (compare.cmake's keys).
function summaryLines(folder) {
  const wall = ['"wall_time_s":', '"real_time_factor":', '"run_folder":', '"plan_solve_time_s":'];
  return fs
    .readFileSync(path.join(folder, "summary.json"), "utf8")
    .split("\n")
    .filter((l) => !wall.some((k) => l.includes(k)))
    .map((l) => l.replace(/,$/, ""));
}

test("two nodes in lock-step give the in-process summary.json, seed for seed", async () => {
  fs.mkdirSync(OUT, { recursive: true });
  const t0 = Date.now();
  const inproc = spawnSync(BIN, ["run", SCENARIO, "--seed", "1", "--json", "--out", path.join(OUT, "in-process")], { encoding: "utf8" });
  assert.ok(inproc.status === 0 || inproc.status === 1, `tandem run exited ${inproc.status}: ${inproc.stderr}`);
  const inprocFolder = JSON.parse(inproc.stdout).run_folder;
  const t1 = Date.now();
  const common = ["--lockstep", "--domain", DOMAIN, "--seed", "1", "--wait", "20"];
  const tracking = run(["node", "tracking", SCENARIO, ...common]);
  const control = await run(["node", "control", SCENARIO, ...common, "--json", "--out", path.join(OUT, "nodes")]);
  const tr = await tracking;
  const t2 = Date.now();
  assert.equal(control.code, inproc.status, `control node exited ${control.code}: ${control.stderr}`);
  assert.equal(tr.code, 0, `tracking node exited ${tr.code}: ${tr.stderr}`);
  const result = JSON.parse(control.stdout);
  const periods = 2 * 4000; // two methods x 4 s at 1 kHz
  assert.ok(result.node.answers >= periods, `answers ${result.node.answers} < ${periods}`);
  assert.equal(result.node.malformed_samples, 0);
  const expected = summaryLines(inprocFolder), actual = summaryLines(result.run_folder);
  assert.ok(expected.length > 20, "the in-process summary has its metrics");
  assert.deepEqual(actual, expected);
  console.log(`in-process ${(t1 - t0) / 1e3} s, two nodes ${(t2 - t1) / 1e3} s wall; ` +
              `answer wait mean ${result.node.answer_wait_mean_ms.toFixed(3)} ms, max ${result.node.answer_wait_max_ms.toFixed(1)} ms`);
});

test("bad input: a scenario that is not a safety one, a lease of 0: exit 2 with one line", () => {
  const demo = spawnSync(BIN, ["node", "control", path.join(SRC, "scenarios", "demo.yaml"), "--domain", DOMAIN], { encoding: "utf8" });
  assert.equal(demo.status, 2, demo.stderr);
  assert.match(demo.stderr, /^error: .*type.*safety/);
  assert.equal(demo.stderr.trim().split("\n").length, 1, demo.stderr);
  const lease = spawnSync(BIN, ["node", "tracking", SCENARIO, "--lease", "0", "--domain", DOMAIN], { encoding: "utf8" });
  assert.equal(lease.status, 2, lease.stderr);
  assert.match(lease.stderr, /--lease/);
  assert.equal(lease.stderr.trim().split("\n").length, 1, lease.stderr);
});
