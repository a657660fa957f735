// The assembly cell's task events and schedule on DDS (issue 20, docs/distribution.md):
// `tandem run <cell> --dds` publishes rt/tandem/events (TaskEvent) and rt/tandem/schedule
// (Schedule), reliable and transient local. Readers started only after the run has printed its
// result (the writers kept by --dds-linger) still get them, and they are what the run folder
// says: a started and an ended event per row of tasks.csv at its times, a re-plan event per
// applied re-plan of replans.csv, and the schedule in force the last one applied.
"use strict";
const { test } = require("node:test");
const assert = require("node:assert/strict");
const { spawn } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");

const BIN = process.env.TANDEM_BINARY;
const SRC = process.env.TANDEM_SOURCE_DIR;
const OUT = path.join(process.env.TANDEM_NODE_OUT || os.tmpdir(), `cell-events-${process.pid}`);
const SCENARIO = path.join(SRC, "tests", "nodes", "cell-two-nodes.yaml");
const DOMAIN = "163"; // this test's own DDS domain

function run(args, onStdout, started) {
  return new Promise((resolve) => {
    const p = spawn(BIN, args, { stdio: ["ignore", "pipe", "pipe"] });
    if (started) started(p);
    let stdout = "", stderr = "";
    p.stdout.on("data", (d) => {
      stdout += d;
      if (onStdout) onStdout(stdout);
    });
    p.stderr.on("data", (d) => (stderr += d));
    p.on("close", (code) => resolve({ code, stdout, stderr }));
  });
}

function csv(file) {
  const [head, ...rows] = fs.readFileSync(file, "utf8").trim().split("\n");
  const keys = head.split(",");
  return rows.map((r) => Object.fromEntries(r.split(",").map((v, i) => [keys[i], v])));
}

const stamp = (h) => h.stamp.sec + h.stamp.nanosec * 1e-9;

test("a late reader gets the run's task events and the schedule in force", async () => {
  fs.mkdirSync(OUT, { recursive: true });
  let printed;
  const done = new Promise((resolve) => (printed = resolve));
  let proc;
  const cell = run(["run", SCENARIO, "--seed", "1", "--json", "--out", OUT, "--dds", "--dds-domain", DOMAIN,
                    "--dds-linger", "10"], (s) => { if (s.includes("\n")) printed(s); }, (p) => (proc = p));
  const result = JSON.parse(await Promise.race([done, cell.then((r) => r.stdout)]));
  const folder = result.run_folder;
  const tasks = csv(path.join(folder, "tasks.csv"));
  const replans = csv(path.join(folder, "replans.csv")).filter((r) => r.applied === "1");
  assert.ok(tasks.length >= 5 && replans.length >= 1, `${tasks.length} tasks, ${replans.length} re-plans`);
  assert.equal(result.dds.events, 2 * tasks.length + replans.length);
  // The run is over (its result printed): these readers join late.
  const count = 2 * tasks.length + replans.length;
  const [ev, sc] = await Promise.all([
    run(["echo", "rt/tandem/events", "--domain", DOMAIN, "--count", String(count), "--timeout", "6"]),
    run(["echo", "rt/tandem/schedule", "--domain", DOMAIN, "--count", "1", "--timeout", "6"]),
  ]);
  proc.kill("SIGTERM");  // done with its lingering writers
  const c = await cell;
  assert.ok(c.code === 0 || c.code === null, c.stderr);
  assert.equal(ev.code, 0, ev.stderr);
  assert.equal(sc.code, 0, sc.stderr);
  const events = ev.stdout.trim().split("\n").map((l) => JSON.parse(l));
  assert.equal(events.length, count);
  for (const e of events) assert.deepEqual([e.method, e.cycle], ["two_layer", 1]);
  const started = events.filter((e) => e.kind === 0), ended = events.filter((e) => e.kind === 1);
  const t0 = Math.min(...started.map((e) => stamp(e.header)));  // the cycle's first dispatch: 0.000 in tasks.csv
  for (const row of tasks) {
    const s = started.filter((e) => e.task === row.task && e.worker === row.worker);
    const f = ended.filter((e) => e.task === row.task && e.worker === row.worker);
    assert.equal(s.length, 1, `one start of ${row.task} by ${row.worker}`);
    assert.equal(f.length, 1, `one end of ${row.task} by ${row.worker}`);
    // tasks.csv has 3 decimals
    assert.ok(Math.abs(stamp(s[0].header) - t0 - Number(row.start_s)) < 6e-4, `${row.task} start ${stamp(s[0].header) - t0} vs ${row.start_s}`);
    assert.ok(Math.abs(stamp(f[0].header) - t0 - Number(row.end_s)) < 6e-4, `${row.task} end ${stamp(f[0].header) - t0} vs ${row.end_s}`);
  }
  const replanned = events.filter((e) => e.kind === 3);
  assert.equal(replanned.length, replans.length);
  // The schedule in force: the last re-plan's, published when it was applied, its tasks done by
  // the workers it names (what ran followed it).
  const schedule = JSON.parse(sc.stdout.trim().split("\n")[0]);
  assert.equal(schedule.revision, 1 + replans.length);
  assert.deepEqual([schedule.method, schedule.cycle], ["two_layer", 1]);
  assert.ok(Math.abs(stamp(schedule.header) - stamp(replanned.at(-1).header)) < 1e-9);
  assert.ok(schedule.entries.length >= 1);
  for (const e of schedule.entries) {
    const row = tasks.find((r) => r.task === e.task);
    assert.ok(row, `${e.task} ran`);
    assert.equal(row.worker, e.worker, `${e.task}: planned for ${e.worker}, ran by ${row.worker}`);
    assert.ok(e.start >= stamp(schedule.header) - 1e-9 && e.end > e.start, `${e.task} ${e.start}..${e.end}`);
  }
  console.log(`${events.length} events, schedule revision ${schedule.revision} with ${schedule.entries.length} entries`);
});
