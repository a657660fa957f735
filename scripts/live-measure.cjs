#!/usr/bin/env node
// Measures `tandem run <scenario> --live` (docs/live-view.md, "Figures"): the paced loop's
// overruns and wake-up lateness with no client and with three clients (one stalled on purpose:
// connected and subscribed to everything, never reading), the server's RSS over the run, and
// the latency from the sink's write() to a client's receipt (p50/p95/max). By hand, not in CI:
//
//   NODE_PATH=build/npm/node_modules node scripts/live-measure.cjs build/tandem \
//     scenarios/safety-pick-place.yaml [extra run args, e.g. --duration 8]
"use strict";
const { spawn } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const readline = require("node:readline");
const { performance } = require("node:perf_hooks");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const [bin, scenario, ...extra] = process.argv.slice(2);
if (!bin || !scenario) {
  console.error("usage: live-measure.cjs <tandem binary> <scenario.yaml> [run args]");
  process.exit(2);
}
const out = fs.mkdtempSync(path.join(os.tmpdir(), "tandem-live-measure-"));
const wallNs = () => BigInt(Math.round((performance.timeOrigin + performance.now()) * 1e6));

function rssKb(pid) {
  try {
    const m = /VmRSS:\s+(\d+)/.exec(fs.readFileSync(`/proc/${pid}/status`, "utf8"));
    return m ? Number(m[1]) : null;
  } catch {
    return null;
  }
}

/// One live run; `clients` (0 or 3) connect before it starts. Resolves with its figures.
function liveRun(clients) {
  return new Promise((resolve, reject) => {
    const tap = path.join(out, `tap-${clients}.csv`);
    const args = ["run", scenario, "--live", "--port", "0", "--json", "--out", out, ...extra];
    if (clients > 0) args.push("--live-wait", String(clients), "--live-tap-times", tap);
    const proc = spawn(bin, args, { stdio: ["ignore", "pipe", "inherit"] });
    const lines = [];
    const rss = [];
    const sampler = setInterval(() => {
      const kb = rssKb(proc.pid);
      if (kb !== null) rss.push(kb);
    }, 100);
    const received = []; // [channel, log time ns, receipt wall ns]
    const sockets = [];
    readline.createInterface({ input: proc.stdout }).on("line", (l) => {
      lines.push(l);
      if (lines.length !== 1 || clients === 0) return;
      const { port } = JSON.parse(l);
      for (let k = 0; k < clients; k++) {
        const stalled = k === 0;
        const ws = new WebSocket(`ws://127.0.0.1:${port}/`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
        sockets.push(ws);
        const c = new FoxgloveClient({ ws });
        const subs = new Map();
        c.on("error", () => {});
        c.on("advertise", (chs) => {
          for (const ch of chs) subs.set(c.subscribe(ch.id), ch.id);
          // Stalled on purpose: subscribed to everything, then never reads its socket again.
          if (stalled) setTimeout(() => ws._socket.pause(), 50);
        });
        if (!stalled)
          c.on("message", (m) => received.push([subs.get(m.subscriptionId), m.timestamp, wallNs()]));
      }
    });
    proc.on("exit", (code) => {
      clearInterval(sampler);
      for (const ws of sockets) ws.terminate();
      if (code !== 0 && code !== 1) return reject(new Error(`tandem exited ${code}`));
      const stats = JSON.parse(lines[lines.length - 1]);
      const r = { clients, rss_max_mb: Math.max(...rss) / 1024, rss_median_mb: rss.sort((a, b) => a - b)[rss.length >> 1] / 1024, ...stats };
      if (clients > 0) {
        const taps = new Map();
        for (const row of fs.readFileSync(tap, "utf8").trim().split("\n").slice(1)) {
          const [ch, t, w] = row.split(",");
          taps.set(`${ch}:${t}`, BigInt(w));
        }
        const lat = [];
        for (const [ch, t, w] of received) {
          const tw = taps.get(`${ch}:${t}`);
          if (tw !== undefined) lat.push(Number(w - tw) / 1e6);
        }
        lat.sort((a, b) => a - b);
        const q = (p) => lat[Math.min(lat.length - 1, Math.floor(p * lat.length))];
        r.latency_ms = { messages: lat.length, p50: q(0.5), p95: q(0.95), max: lat[lat.length - 1] };
      }
      resolve(r);
    });
  });
}

(async () => {
  const none = await liveRun(0);
  const three = await liveRun(3);
  console.log(JSON.stringify({ scenario, extra, no_client: none, three_clients: three }, null, 1));
  fs.rmSync(out, { recursive: true, force: true });
})();
