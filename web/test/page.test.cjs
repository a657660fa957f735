// Our page in Debian's Chromium (playwright-core), on `tandem serve --replay` of a short safety
// run made here: it loads with no console error, draws the robot's capsules and the person's 12,
// renders at >= 30 frames/s, plots the run's CSV clearance to 1e-6, pauses and steps the replay;
// a screenshot goes to $TANDEM_NODE_OUT/page.png. Then the run's report.html from file://: its
// offline 3-D replay loads with no console error and draws the same capsules (report.png). Last, a
// scheduling run's replay: the Gantt of /schedule with OE-DTW's end estimates (gantt.png).
'use strict';

const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const readline = require('node:readline');
const { spawn, execFileSync } = require('node:child_process');
const { chromium } = require('playwright-core');

const BINARY = process.env.TANDEM_BINARY;
const SOURCE = process.env.TANDEM_SOURCE_DIR;
const OUT = process.env.TANDEM_NODE_OUT || path.join(os.tmpdir(), 'tandem-node-out');
// Headless Chromium draws WebGL in software (SwiftShader) and paces requestAnimationFrame by a
// 60 Hz vsync: a frame that takes a little over 16.7 ms waits for the next tick, which halves
// the rate to 30/s (measured 29.6-35.9 frames/s here with vsync, 43.6-43.9 without on the idle
// machine, 34.6 with one core busy). Without the vsync grid the counter measures what the page
// itself can draw, which is the question (a browser on a GPU has frames to spare).
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run',
  '--disable-gpu-vsync', '--disable-frame-rate-limit'];
const RUN_S = 12;         // s of the safety run (the person stands at the table from 5 s on,
                          // reaches across the robot's path at about 10.6 s)
const FPS_WINDOW_MS = 2000;
const WARM_UP_MS = 3000;

/// A short safety run: safety-pick-place with one person and the CBF only. Returns its folder.
function makeSafetyRun(dir) {
  const yaml = fs.readFileSync(path.join(SOURCE, 'scenarios/safety-pick-place.yaml'), 'utf8')
    .replace(/^  people: \d+/m, '  people: 1')
    .replace(/^  methods: \[.*\]/m, '  methods: [cbf]');
  assert.match(yaml, /people: 1\n/);
  assert.match(yaml, /methods: \[cbf\]/);
  const file = path.join(dir, 'safety-page.yaml');
  fs.writeFileSync(file, yaml);
  const out = execFileSync(BINARY, ['run', file, '--out', dir, '--duration', String(RUN_S), '--json'],
                           { encoding: 'utf8', timeout: 120000 });
  return JSON.parse(out.trim().split('\n').pop()).run_folder;
}

/// `tandem serve --replay folder --port 0 --loop --json [extra]`; resolves to { url, child } once it listens.
function serve(folder, extra = []) {
  const child = spawn(BINARY, ['serve', '--replay', folder, '--port', '0', '--loop', '--json', ...extra],
                      { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolve, reject) => {
    const lines = readline.createInterface({ input: child.stdout });
    lines.once('line', (line) => {
      const info = JSON.parse(line);
      resolve({ url: info.url || `http://127.0.0.1:${info.port}/`, child });
    });
    child.once('exit', (code) => reject(new Error(`tandem serve exited with ${code}`)));
    child.once('error', reject);
  });
}

/// The rows of a CSV file as objects of numbers.
function readCsv(file) {
  const [head, ...rows] = fs.readFileSync(file, 'utf8').trim().split('\n');
  const names = head.split(',');
  return rows.map((r) => Object.fromEntries(r.split(',').map((v, i) => [names[i], Number(v)])));
}

/// Chromium with an empty profile of its own; close() also removes the profile.
async function launch(viewport) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'tandem-chromium-'));
  try {
    const context = await chromium.launchPersistentContext(profile, {
      executablePath: '/usr/bin/chromium', args: CHROMIUM_ARGS, viewport });
    const page = context.pages()[0] || (await context.newPage());
    return { page, close: async () => {
      await context.close();
      fs.rmSync(profile, { recursive: true, force: true });
    } };
  } catch (e) {
    fs.rmSync(profile, { recursive: true, force: true });
    throw e;
  }
}

function watchConsole(page) {
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  return errors;
}

let dir, folder;
test.before(() => {
  assert.ok(BINARY && SOURCE, 'TANDEM_BINARY and TANDEM_SOURCE_DIR must be set (ctest does)');
  fs.mkdirSync(OUT, { recursive: true });
  dir = fs.mkdtempSync(path.join(os.tmpdir(), 'tandem-page-'));
  folder = makeSafetyRun(dir);
});
test.after(() => fs.rmSync(dir, { recursive: true, force: true }));

test('page on tandem serve --replay: capsules, frame rate, clearance, replay control', async () => {
  const { url, child } = await serve(folder);
  let browser = null;
  try {
    browser = await launch({ width: 1440, height: 900 });
    const page = browser.page;
    const errors = watchConsole(page);
    await page.goto(url);
    await page.waitForFunction(() => window.__tandem && window.__tandem.robotCapsules > 0 &&
                               window.__tandem.personCapsules > 0, null, { timeout: 20000 });
    const caps = await page.evaluate(() => [window.__tandem.robotCapsules, window.__tandem.personCapsules]);
    assert.ok(caps[0] > 0, `robot capsules: ${caps[0]}`);
    assert.equal(caps[1], 12, 'person capsules');

    // Frames rendered over a 2 s window (the replay loops, so data keeps coming), after the
    // first seconds (shader compilation, JIT, the view settling its resolution).
    await page.waitForTimeout(WARM_UP_MS);
    const a = await page.evaluate(() => [window.__tandem.frames, performance.now()]);
    await page.waitForTimeout(FPS_WINDOW_MS);
    const b = await page.evaluate(() => [window.__tandem.frames, performance.now()]);
    const fps = (1e3 * (b[0] - a[0])) / (b[1] - a[1]);
    console.log(`page: ${fps.toFixed(1)} frames/s over ${(b[1] - a[1]).toFixed(0)} ms`);

    // The plotted clearance at a chosen time against the run's CSV.
    const rows = readCsv(path.join(folder, 'trace-cbf.csv'));
    const chosen = 6.013;  // between samples: the nearest one is compared
    await page.waitForFunction((t) => window.__tandem.sampleTimeAt(t) !== null &&
                               Math.abs(window.__tandem.sampleTimeAt(t) - t) < 0.02, chosen,
                               { timeout: 20000 });
    const [ts, plotted] = await page.evaluate((t) => [window.__tandem.sampleTimeAt(t),
                                                      window.__tandem.clearanceAt(t)], chosen);
    const row = rows.reduce((best, r) => (Math.abs(r.t - ts) < Math.abs(best.t - ts) ? r : best));
    assert.ok(Math.abs(row.t - ts) < 1e-9, `CSV row t ${row.t} vs plotted sample t ${ts}`);
    assert.ok(Math.abs(plotted - row.clearance_m) <= 1e-6,
              `plotted clearance ${plotted} m at t ${ts} s vs CSV ${row.clearance_m} m`);

    // Pause: no new frames; step: the replay moves on by one 20 ms frame.
    await page.click('#btn-pause');
    await page.waitForTimeout(400);
    const paused = await page.evaluate(() => window.__tandem.lastTime);
    await page.waitForTimeout(300);
    assert.equal(await page.evaluate(() => window.__tandem.lastTime), paused, 'time moves while paused');
    await page.click('#btn-step');
    await page.waitForFunction((t) => window.__tandem.lastTime !== t, paused, { timeout: 5000 });
    const stepped = await page.evaluate(() => window.__tandem.lastTime);
    assert.ok(Math.abs(stepped - paused - 0.02) < 1e-6 || stepped < paused,  // or looped to 0
              `step: ${paused} s -> ${stepped} s`);
    // Seek to the chosen time (paused: the frame at that time is sent).
    await page.evaluate((t) => {
      const s = document.getElementById('seek');
      s.value = String(t);
      s.dispatchEvent(new Event('change'));
    }, 2.0);
    await page.waitForFunction(() => Math.abs(window.__tandem.lastTime - 2.0) < 0.021, null, { timeout: 5000 });
    // The screenshot: paused at the reach (the view draws once more at full resolution).
    await page.evaluate((t) => {
      const s = document.getElementById('seek');
      s.value = String(t);
      s.dispatchEvent(new Event('change'));
    }, 10.6);
    await page.waitForFunction(() => Math.abs(window.__tandem.lastTime - 10.6) < 0.021, null, { timeout: 5000 });
    await page.waitForTimeout(800);
    await page.screenshot({ path: path.join(OUT, 'page.png') });
    assert.deepEqual(errors, [], 'console errors');
    assert.ok(fps >= 30, `frame rate ${fps.toFixed(1)}/s < 30/s`);  // after the screenshot
  } finally {
    child.kill('SIGTERM');
    if (browser) await browser.close();
  }
});

test('report.html: the offline 3-D replay from file://', async () => {
  const report = path.join(folder, 'report.html');
  assert.match(fs.readFileSync(report, 'utf8'), /replay\/report_replay\.js/);
  const browser = await launch({ width: 1100, height: 900 });
  try {
    const page = browser.page;
    const errors = watchConsole(page);
    await page.goto('file://' + report);
    await page.waitForFunction(() => window.__tandemReplay && window.__tandemReplay.frames > 1,
                               null, { timeout: 20000 });
    const r = await page.evaluate(() => ({ robot: window.__tandemReplay.robotCapsules,
      person: window.__tandemReplay.personCapsules, count: window.__tandemReplay.count }));
    assert.ok(r.robot > 0, `robot capsules: ${r.robot}`);
    assert.equal(r.person, 12, 'person capsules');
    assert.equal(r.count, readCsv(path.join(folder, 'trace-cbf.csv')).length, 'frames vs trace rows (both 50 Hz)');
    await page.locator('#tandem-replay').scrollIntoViewIfNeeded();
    await page.screenshot({ path: path.join(OUT, 'report.png') });
    assert.deepEqual(errors, [], 'console errors');
  } finally {
    await browser.close();
  }
});

test('page on tandem serve --replay of a scheduling run: the Gantt with OE-DTW end estimates', async () => {
  const out = path.join(dir, 'scheduling');
  fs.mkdirSync(out);
  const run = execFileSync(BINARY, ['run', path.join(SOURCE, 'scenarios/scheduling-counterweight-line.yaml'),
                                    '--out', out, '--json'], { encoding: 'utf8', timeout: 120000 });
  const { url, child } = await serve(JSON.parse(run.trim().split('\n').pop()).run_folder, ['--speed', '4']);
  const browser = await launch({ width: 1100, height: 800 });
  try {
    const page = browser.page;
    const errors = watchConsole(page);
    await page.goto(url);
    // The plan first (every task, no estimate), then cycle 1 as run with estimates on the
    // running human task. The replay loops, so both are seen.
    await page.waitForFunction(() => window.__tandem.gantt.estimates > 0 && window.__tandem.gantt.workers >= 2,
                               null, { timeout: 30000 });
    const g = await page.evaluate(() => window.__tandem.gantt);
    assert.ok(g.bars >= 2, JSON.stringify(g));
    assert.equal(await page.locator('#gantt-panel').isVisible(), true, 'the Gantt panel is shown');
    await page.locator('#gantt-panel').scrollIntoViewIfNeeded();
    await page.screenshot({ path: path.join(OUT, 'gantt.png') });
    assert.deepEqual(errors, [], 'console errors');
  } finally {
    child.kill('SIGTERM');
    await browser.close();
  }
});
