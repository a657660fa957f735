// run.mcap checked with the ecosystem's own libraries: @mcap/core reads it (indexed, with a
// counting readable, and streamed), every foxglove.* message validates against
// @foxglove/schemas' JSON Schemas (ajv), every tandem.* message against the schema the file
// carries, and the plots equal the run's own CSV files. The runs are made here: a trimmed
// safety scenario (1 person, CBF, 4 s), the demo (4 s), the counterweight scheduling line and a
// prediction closed loop (1 person, cbf+prediction, 8 s).
'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const { execFileSync } = require('node:child_process');
const fs = require('node:fs');
const path = require('node:path');
const { McapIndexedReader, McapStreamReader } = require('@mcap/core');
const foxglove = require('@foxglove/schemas/jsonschema');
const Ajv = require('ajv');

const BIN = process.env.TANDEM_BINARY;
const SRC = process.env.TANDEM_SOURCE_DIR;
const OUT = path.join(process.env.TANDEM_NODE_OUT || path.join(require('node:os').tmpdir(), 'tandem-node'), 'mcap');

function runScenario(scenarioFile, name, args = ['--duration', '4']) {
  const out = path.join(OUT, name);
  fs.rmSync(out, { recursive: true, force: true });
  fs.mkdirSync(out, { recursive: true });
  execFileSync(BIN, ['run', scenarioFile, ...args, '--out', out, '--json'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const folders = fs.readdirSync(out);
  assert.equal(folders.length, 1, `one run folder under ${out}`);
  return path.join(out, folders[0]);
}

function readCsv(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  const header = lines[0].split(',');
  const rows = lines.slice(1).map((l) => l.split(','));
  return { header, rows, col: (name) => rows.map((r) => r[header.indexOf(name)]) };
}

// A file-handle readable that counts the bytes it is asked for.
async function openCounted(file) {
  const fh = await fs.promises.open(file, 'r');
  const size = (await fh.stat()).size;
  const counter = { bytes: 0 };
  const readable = {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      counter.bytes += Number(length);
      const buf = Buffer.alloc(Number(length));
      const { bytesRead } = await fh.read(buf, 0, Number(length), Number(offset));
      assert.equal(bytesRead, Number(length));
      return buf;
    },
  };
  return { fh, size, counter, reader: await McapIndexedReader.Initialize({ readable }) };
}

async function readAll(reader) {
  const decoder = new TextDecoder();
  const byTopic = new Map();
  const topicOf = new Map([...reader.channelsById.values()].map((c) => [c.id, c.topic]));
  let last = -1n;
  for await (const m of reader.readMessages()) {
    assert.ok(m.logTime >= last, 'messages in log-time order');
    last = m.logTime;
    const topic = topicOf.get(m.channelId);
    if (!byTopic.has(topic)) byTopic.set(topic, []);
    byTopic.get(topic).push({ t: m.logTime, value: JSON.parse(decoder.decode(m.data)) });
  }
  return byTopic;
}

const ajv = new Ajv({ strict: false, allErrors: true });
const published = { 'foxglove.SceneUpdate': ajv.compile(foxglove.SceneUpdate), 'foxglove.FrameTransforms': ajv.compile(foxglove.FrameTransforms) };

// Every object schema in ours with a foxglove title requires what the published one requires.
function sameRequired(ours, theirs, where) {
  if (!ours || typeof ours !== 'object') return;
  if (ours.type === 'object' && ours.title && ours.title.startsWith('foxglove.')) {
    assert.deepEqual([...(ours.required || [])].sort(), [...(theirs.required || [])].sort(), `required of ${where}`);
    for (const k of Object.keys(theirs.properties || {})) assert.ok(ours.properties[k], `${where}.${k} in our schema`);
  }
  for (const k of Object.keys(ours.properties || {})) sameRequired(ours.properties[k], theirs.properties[k], `${where}.${k}`);
  if (ours.items) sameRequired(ours.items, theirs.items, `${where}[]`);
}

function checkSchemas(reader, byTopic) {
  const decoder = new TextDecoder();
  for (const channel of reader.channelsById.values()) {
    const schema = reader.schemasById.get(channel.schemaId);
    assert.equal(channel.messageEncoding, 'json');
    assert.equal(schema.encoding, 'jsonschema');
    const ours = JSON.parse(decoder.decode(schema.data));
    const messages = byTopic.get(channel.topic) || [];
    if (schema.name.startsWith('foxglove.')) {
      const validate = published[schema.name];
      assert.ok(validate, `a published schema for ${schema.name}`);
      sameRequired(ours, foxglove[schema.name.slice('foxglove.'.length)], schema.name);
      for (const m of messages) assert.ok(validate(m.value), `${channel.topic}: ${ajv.errorsText(validate.errors)}`);
    } else {
      assert.match(schema.name, /^tandem\./);
      const validate = ajv.compile(ours);
      for (const m of messages) assert.ok(validate(m.value), `${channel.topic}: ${ajv.errorsText(validate.errors)}`);
    }
  }
}

function streamPass(file) {
  const s = new McapStreamReader({ includeChunks: true, validateCrcs: true });
  s.append(fs.readFileSync(file));
  const counts = {};
  for (let r; (r = s.nextRecord());) counts[r.type] = (counts[r.type] || 0) + 1;
  assert.ok(s.done(), 'the stream reader reached the footer');
  return counts;
}

const ns = (t) => BigInt(Math.round(Number(t) * 1e9));
const csvValue = (text) => (text === 'nan' ? null : Number(text));

test('safety run: run.mcap holds the CBF run with scene, plots and events', async () => {
  const yaml = fs.readFileSync(path.join(SRC, 'scenarios/safety-pick-place.yaml'), 'utf8')
    .replace(/^(\s*)people:\s*\d+/m, '$1people: 1')
    .replace(/^(\s*)methods:\s*\[[^\]]*\]/m, '$1methods: [cbf]');
  fs.mkdirSync(OUT, { recursive: true });
  const scenario = path.join(OUT, 'safety-pick-place.yaml');
  fs.writeFileSync(scenario, yaml);
  const folder = runScenario(scenario, 'safety');
  const file = path.join(folder, 'run.mcap');
  const { fh, size, counter, reader } = await openCounted(file);
  try {
    const topics = [...reader.channelsById.values()].map((c) => c.topic).sort();
    assert.deepEqual(topics, ['/capsules', '/events', '/plot/safety', '/scene', '/tf']);
    const schemaOf = (topic) => reader.schemasById.get([...reader.channelsById.values()].find((c) => c.topic === topic).schemaId).name;
    assert.equal(schemaOf('/scene'), 'foxglove.SceneUpdate');
    assert.equal(schemaOf('/tf'), 'foxglove.FrameTransforms');
    assert.equal(schemaOf('/plot/safety'), 'tandem.SafetyPlot');
    const meta = [];
    for await (const m of reader.readMetadata({ name: 'tandem' })) meta.push(Object.fromEntries(m.metadata));
    assert.equal(meta.length, 1);
    assert.equal(meta[0].method, 'cbf');
    assert.equal(meta[0].scenario, 'safety-pick-place');
    assert.equal(meta[0].person, '1');

    const byTopic = await readAll(reader);
    const trace = readCsv(path.join(folder, 'trace-cbf.csv'));
    const t = trace.col('t');
    const plot = byTopic.get('/plot/safety');
    assert.equal(plot.length, trace.rows.length);
    assert.equal(plot[0].t, ns(t[0]));
    assert.equal(plot.at(-1).t, ns(t.at(-1)));
    assert.equal(byTopic.get('/scene').length, trace.rows.length, '50 Hz scene, one per trace row');
    assert.equal(byTopic.get('/tf').length, trace.rows.length);
    assert.equal(reader.statistics.messageCount, BigInt([...byTopic.values()].reduce((n, v) => n + v.length, 0)));
    for (const field of ['clearance_m', 'clearance_mujoco_m', 'rate', 'mode', 't']) {
      const csv = trace.col(field);
      plot.forEach((m, i) => {
        const want = csvValue(csv[i]);
        if (want === null) assert.equal(m.value[field], null, `${field} row ${i}`);
        else assert.ok(Math.abs(m.value[field] - want) <= 1e-9, `${field} row ${i}: ${m.value[field]} vs ${csv[i]}`);
      });
    }
    const scene = byTopic.get('/scene')[0].value;
    const ids = scene.entities.map((e) => e.id);
    for (const id of ['robot', 'tool', 'person/0', 'closest', 'path/nominal', 'path/executed']) assert.ok(ids.includes(id), id);
    const person = scene.entities.find((e) => e.id === 'person/0');
    assert.equal(person.cylinders.length, 12, 'the 12 body capsules');
    const capsules = byTopic.get('/capsules')[0].value;
    assert.equal(capsules.people[0].length, 12);
    // The closest approach of the scene is the trace's true clearance (the same capsules).
    const closest = byTopic.get('/capsules').map((m) => m.value.closest.distance);
    trace.col('clearance_m').forEach((c, i) => assert.ok(Math.abs(closest[i] - Number(c)) < 1e-6, `clearance row ${i}`));
    checkSchemas(reader, byTopic);

    // Seek: from mid-run, the index takes the reader to one chunk, not through the file.
    assert.ok(reader.chunkIndexes.length >= 4, `${reader.chunkIndexes.length} chunks`);
    const seek = await openCounted(file);
    const afterOpen = seek.counter.bytes;
    const mid = (reader.statistics.messageStartTime + reader.statistics.messageEndTime) / 2n;
    let n = 0;
    for await (const m of seek.reader.readMessages({ startTime: mid })) {
      assert.ok(m.logTime >= mid);
      if (++n === 20) break;
    }
    const used = seek.counter.bytes - afterOpen;
    assert.ok(used < size / 4, `seeking read ${used} of ${size} bytes`);
    assert.ok(afterOpen < size / 10, `opening read ${afterOpen} of ${size} bytes`);
    await seek.fh.close();

    const counts = streamPass(file);
    assert.equal(counts.Message, Number(reader.statistics.messageCount));
    assert.equal(counts.Chunk, reader.chunkIndexes.length);
    assert.ok(counter.bytes >= size * 0.9, 'the full pass read the chunks');
  } finally {
    await fh.close();
  }
});

test('demo run: run.mcap holds its signals, events and robot scene', async () => {
  const folder = runScenario(path.join(SRC, 'scenarios/demo.yaml'), 'demo');
  const file = path.join(folder, 'run.mcap');
  const { fh, reader } = await openCounted(file);
  try {
    const topics = [...reader.channelsById.values()].map((c) => c.topic).sort();
    assert.deepEqual(topics, ['/capsules', '/events', '/plot/interaction', '/plot/signals', '/scene', '/tf']);
    const byTopic = await readAll(reader);
    const signals = readCsv(path.join(folder, 'signals.csv'));
    // /plot/interaction: every row; /plot/signals: whole rows at 50 Hz (every 10th 500 Hz row).
    const interaction = byTopic.get('/plot/interaction');
    assert.equal(interaction.length, signals.rows.length);
    assert.equal(interaction[0].t, ns(signals.col('t')[0]));
    assert.equal(interaction.at(-1).t, ns(signals.col('t').at(-1)));
    const stiffness = signals.col('arm_stiffness');
    interaction.forEach((m, i) => assert.equal(m.value.stiffness, csvValue(stiffness[i]), `stiffness row ${i}`));
    const rows = byTopic.get('/plot/signals');
    assert.equal(rows.length, Math.ceil(signals.rows.length / 10));
    const rowAt = new Map(signals.col('t').map((t, i) => [ns(t), i]));
    for (const m of rows) {
      const i = rowAt.get(m.t);
      assert.ok(i !== undefined && i % 10 === 0, `a /plot/signals message at a row's time (${m.t})`);
      for (const name of signals.header) {
        const want = csvValue(signals.rows[i][signals.header.indexOf(name)]);
        assert.ok(want === null ? m.value[name] === null : Math.abs(m.value[name] - want) <= 1e-9 * Math.max(1, Math.abs(want)), `${name} row ${i}`);
      }
    }
    const events = readCsv(path.join(folder, 'events.csv')).rows.filter((r) => r[1] !== 'dropped');
    assert.equal((byTopic.get('/events') || []).length, events.length);
    // 50 Hz frames from 500 Hz rows.
    const scene = byTopic.get('/scene');
    assert.ok(Math.abs(scene.length - 4 * 50) <= 2, `${scene.length} frames`);
    assert.ok(scene[0].value.entities.some((e) => e.id === 'robot' && e.cylinders.length >= 3));
    checkSchemas(reader, byTopic);
    streamPass(file);
  } finally {
    await fh.close();
  }
});

test('scheduling run: /schedule is the plan, then cycle 1 as run with OE-DTW end estimates', async () => {
  const folder = runScenario(path.join(SRC, 'scenarios/scheduling-counterweight-line.yaml'), 'scheduling', []);
  const file = path.join(folder, 'run.mcap');
  const { fh, reader } = await openCounted(file);
  try {
    const byTopic = await readAll(reader);
    checkSchemas(reader, byTopic);
    const schedule = byTopic.get('/schedule');
    const cycles = readCsv(path.join(folder, 'cycles.csv'));
    const row = cycles.rows.findIndex((r) => r[0] === 'two_layer' && r[1] === '1');
    const cycleTime = Number(cycles.col('cycle_time_s')[row]);
    // The last message: every task of the cycle finished, the last end is the cycle time.
    const last = schedule.at(-1).value;
    assert.ok(Math.abs(Math.max(...last.tasks.map((k) => k.end)) - cycleTime) < 1e-3, `last end vs cycles.csv ${cycleTime}`);
    assert.ok(last.tasks.every((k) => k.predicted_end === undefined), 'no estimate once everything is done');
    // Events: a start and an end per executed task.
    const events = byTopic.get('/events').map((e) => e.value);
    const starts = events.filter((e) => e.kind === 'task_start'), finishes = events.filter((e) => e.kind === 'task_end');
    assert.equal(starts.length, finishes.length);
    // Estimates: only on a task running at the message's time (started, its end event later),
    // and they move.
    let estimated = 0;
    const ends = new Set();
    for (const { value } of schedule.slice(1)) {
      for (const k of value.tasks) {
        assert.ok(k.start <= value.t + 1e-9, 'a task shown has started');
        if (k.predicted_end === undefined) continue;
        assert.ok(Number.isFinite(k.predicted_end));
        const what = `${k.id} by ${k.worker}`;
        assert.ok(starts.some((e) => e.text.startsWith(what) && Math.abs(e.t - k.start) < 1e-6), `a task_start event for ${what} at ${k.start}`);
        const end = finishes.find((e) => e.text.startsWith(what) && e.t >= k.start - 1e-6);
        assert.ok(end && end.t > value.t - 1e-6, `${what} still running at ${value.t}`);
        ends.add(`${k.id}:${k.predicted_end.toFixed(3)}`);
        ++estimated;
      }
    }
    assert.ok(estimated > 20, `${estimated} estimates`);
    assert.ok(ends.size > 10, 'OE-DTW moves the predicted ends');
  } finally {
    await fh.close();
  }
});

test('prediction closed-loop run: clearance, intention decisions and events of cbf+prediction', async () => {
  const folder = runScenario(path.join(SRC, 'scenarios/prediction-closed-loop.yaml'), 'prediction-loop',
                             ['--people', '1', '--configs', 'cbf+prediction', '--duration', '8']);
  const { fh, reader } = await openCounted(path.join(folder, 'run.mcap'));
  try {
    const topics = [...reader.channelsById.values()].map((c) => c.topic).sort();
    assert.deepEqual(topics, ['/events', '/plot/intention', '/plot/safety']);
    const meta = [];
    for await (const m of reader.readMetadata({ name: 'tandem' })) meta.push(Object.fromEntries(m.metadata));
    assert.equal(meta[0].method, 'cbf+prediction');
    const byTopic = await readAll(reader);
    checkSchemas(reader, byTopic);
    const trace = readCsv(path.join(folder, 'trace-cbf_prediction.csv'));
    const plot = byTopic.get('/plot/safety');
    assert.equal(plot.length, trace.rows.length);
    trace.col('clearance_m').forEach((c, i) => assert.ok(Math.abs(plot[i].value.clearance_m - Number(c)) <= 1e-9 * Math.max(1, Math.abs(Number(c))), `clearance row ${i}`));
    trace.col('path_rate').forEach((c, i) => assert.ok(Math.abs(plot[i].value.rate - Number(c)) <= 1e-9, `rate row ${i}`));
    const decisions = readCsv(path.join(folder, 'decisions.csv'));
    const intention = byTopic.get('/plot/intention');
    assert.ok(intention.length > 0, 'decisions in 8 s');
    assert.equal(intention.length, decisions.rows.length);
    intention.forEach((m, i) => {
      assert.equal(m.value.decision, decisions.col('intention')[i]);
      assert.equal(m.value.command, decisions.col('command')[i]);
      assert.ok(Math.abs(m.value.t - Number(decisions.col('time')[i])) < 5e-4);
    });
    assert.equal(byTopic.get('/events').length, decisions.rows.length);
  } finally {
    await fh.close();
  }
});

test('cell-assembly run: clearance and every production cycle as run (layer 1 + 2)', async () => {
  const folder = runScenario(path.join(SRC, 'scenarios/cell-assembly-short.yaml'), 'cell-assembly', []);
  const { fh, reader } = await openCounted(path.join(folder, 'run.mcap'));
  try {
    const topics = [...reader.channelsById.values()].map((c) => c.topic).sort();
    assert.deepEqual(topics, ['/events', '/plot/safety', '/schedule']);
    const byTopic = await readAll(reader);
    checkSchemas(reader, byTopic);
    const trace = readCsv(path.join(folder, 'trace-two_layer.csv'));
    const plot = byTopic.get('/plot/safety');
    assert.equal(plot.length, trace.rows.length);
    trace.col('clearance_m').forEach((c, i) => assert.ok(Math.abs(plot[i].value.clearance_m - Number(c)) <= 1e-9 * Math.max(1, Math.abs(Number(c))), `clearance row ${i}`));
    // Every task as run (tasks.csv, in s from its cycle's start) is a task_start event at its
    // cycle's start + its start, and the schedule's bars end as tasks.csv says.
    const tasks = readCsv(path.join(folder, 'tasks.csv'));
    const mine = tasks.rows.filter((r) => r[0] === 'two_layer');
    const starts = byTopic.get('/events').filter((e) => e.value.kind === 'task_start');
    assert.equal(starts.length, mine.length);
    const cycles = readCsv(path.join(folder, 'cycles.csv')).rows.filter((r) => r[0] === 'two_layer');
    const schedule = byTopic.get('/schedule');
    // The plan at the first cycle's start, then a message at each time a task started or ended.
    const scheduleTimes = new Set(schedule.map((m) => m.t));
    for (const e of byTopic.get('/events')) assert.ok(scheduleTimes.has(e.t), `a /schedule message at ${e.t} ns`);
    const cycle1 = new Set(mine.filter((r) => r[1] === '1').map((r) => r[2]));
    assert.deepEqual(new Set(schedule[0].value.tasks.map((k) => k.id)), cycle1, 'the plan holds every task of a cycle');
    assert.ok(schedule[0].t === starts[0].t, 'the plan at the first task start');
    const bars = new Map();
    for (const { value } of schedule) for (const k of value.tasks) bars.set(`${k.id}@${k.start.toFixed(3)}`, k);
    const starts0 = starts.map((e) => e.t);
    for (const r of mine) {
      const d = Number(r[5]) - Number(r[4]);
      const bar = [...bars.values()].find((k) => k.id === r[2] && Math.abs(k.end - k.start - d) < 2e-3);
      assert.ok(bar, `a bar for ${r[2]} lasting ${d} s`);
    }
    assert.equal(cycles.length, 2);
    assert.ok(starts0.every((t, i) => i === 0 || t >= starts0[i - 1]));
  } finally {
    await fh.close();
  }
});
