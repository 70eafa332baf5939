// The soak: a running rockd under a fixed-time mix of everything at once, and what it did.
//   node bench/soak.mjs URL PID SECONDS
// Mix (loops running side by side): cached hits, misses (distinct seeds), previews, 304
// revalidations, bad queries (400), and slow clients that trickle a request head a byte a second
// and idle ones that send nothing (held open by the gate, never by a worker). Reports per kind:
// requests, unexpected answers, p50/p99; overall p99; resident memory sampled every second.
// Exits non-zero if any answer was unexpected (a 5xx other than 503, a wrong status, a reset).
import net from "node:net";
import { readFileSync } from "node:fs";

const [url, pid, seconds] = process.argv.slice(2);
const until = Date.now() + Number(seconds) * 1000;
const { hostname, port } = new URL(url);
const rss = () => Number(readFileSync(`/proc/${pid}/statm`, "utf8").split(" ")[1]) * 4096;
const kinds = {};
function record(kind, ms, ok) {
  const k = (kinds[kind] ||= { n: 0, bad: 0, ms: [] });
  k.n++; if (!ok) k.bad++; k.ms.push(ms);
}
const pct = (a, p) => (a.length ? a.sort((x, y) => x - y)[Math.min(a.length - 1, Math.floor(a.length * p))] : 0);

async function loop(kind, make, expect, pause = 0) {
  let i = 0;
  while (Date.now() < until) {
    const { path, headers } = make(i++);
    const t = performance.now();
    let ok = false;
    try {
      const res = await fetch(url + path, { headers });
      await res.arrayBuffer();
      ok = expect.includes(res.status) || res.status === 503;
    } catch { ok = false; }
    record(kind, performance.now() - t, ok);
    if (pause) await new Promise((r) => setTimeout(r, pause));
  }
}

// Slow and idle clients: opened in waves, each trickling or idling until the server's head
// deadline closes it (408 or a quiet close: both expected), then replaced.
let slowOpened = 0, slowAnswered408 = 0, slowResets = 0;
function slowClient(trickle) {
  if (Date.now() >= until) return;
  slowOpened++;
  const s = net.connect(Number(port), hostname);
  const head = "GET /rock?seed=1 HTTP/1.1\r\nHost: x\r\nX-Slow: " + "y".repeat(200);
  let at = 0, got = "";
  const timer = trickle ? setInterval(() => { if (at < head.length) s.write(head[at++]); }, 1000) : null;
  s.on("data", (d) => { got += d; });
  s.on("error", () => { slowResets++; });
  s.on("close", () => { if (timer) clearInterval(timer); if (got.startsWith("HTTP/1.1 408")) slowAnswered408++; slowClient(trickle); });
}

const memory = [];
const sampler = setInterval(() => memory.push(Math.round(rss() / 2 ** 20)), 1000);
for (let i = 0; i < 100; ++i) slowClient(i % 2 === 0);
let etag = null;
const first = await fetch(url + "/rock?seed=42&iterations=4");
etag = first.headers.get("etag"); await first.arrayBuffer();
await Promise.all([
  loop("hit", () => ({ path: "/rock?seed=42&iterations=4" }), [200]),
  loop("hit", () => ({ path: "/rock?seed=42&iterations=4" }), [200]),
  loop("miss", (i) => ({ path: `/rock?iterations=5&seed=${100000 + i}` }), [200]),
  loop("miss-obj", (i) => ({ path: `/rock?iterations=5&format=obj&seed=${200000 + i}` }), [200], 50),
  loop("preview", (i) => ({ path: `/rock/preview.png?iterations=4&width=256&height=256&seed=${300000 + i}` }), [200], 100),
  loop("304", () => ({ path: "/rock?seed=42&iterations=4", headers: { "If-None-Match": etag } }), [304]),
  loop("bad", (i) => ({ path: `/rock?iterations=${9 + (i % 5)}&seed=x${i}` }), [400], 10),
]);
clearInterval(sampler);
let all = [], bad = 0;
const table = Object.entries(kinds).map(([kind, k]) => {
  all = all.concat(k.ms); bad += k.bad;
  return { kind, requests: k.n, unexpected: k.bad, p50_ms: +pct(k.ms, 0.5).toFixed(2), p99_ms: +pct(k.ms, 0.99).toFixed(2) };
});
console.table(table);
console.log(JSON.stringify({ seconds: Number(seconds), requests: all.length, unexpected: bad, p99_ms: +pct(all, 0.99).toFixed(2),
  slow_clients: { opened: slowOpened, answered_408: slowAnswered408, resets: slowResets },
  resident_mib_each_second: memory, resident_mib_max: Math.max(...memory) }));
process.exit(bad ? 1 : 0);
