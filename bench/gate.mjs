// The connection gate, measured: 2,000 connections that are idle or trickle half a request head
// a byte a second, and meanwhile fresh clients asking /healthz and a cached rock.
//   node bench/gate.mjs URL [CONNECTIONS]
// Prints p50 and max over 100 fresh requests of each, with and without the crowd (same run).
import net from "node:net";
const [url, count = "2000"] = process.argv.slice(2);
const { hostname, port } = new URL(url);

async function timings(path, n) {
  const ms = [];
  for (let i = 0; i < n; ++i) {
    const t = performance.now();
    // A fresh connection each time: a new client, not a kept-alive one.
    const res = await fetch(url + path, { headers: { Connection: "close" } });
    await res.arrayBuffer();
    if (res.status !== 200) throw new Error(`${path}: ${res.status}`);
    ms.push(performance.now() - t);
  }
  ms.sort((a, b) => a - b);
  return { p50_ms: +ms[n >> 1].toFixed(2), max_ms: +ms[n - 1].toFixed(2) };
}

await (await fetch(url + "/rock?seed=42&iterations=4")).arrayBuffer();  // cached from now on
const quiet = { healthz: await timings("/healthz", 100), rock: await timings("/rock?seed=42&iterations=4", 100) };
const crowd = [];
for (let i = 0; i < Number(count); ++i) {
  const s = net.connect(Number(port), hostname);
  s.on("error", () => {});
  if (i % 2) s.write("GET /rock?seed=" + i + " HTTP/1.1\r\nHo");
  crowd.push(s);
}
await new Promise((r) => setTimeout(r, 1000));
const trickle = setInterval(() => { for (let i = 1; i < crowd.length; i += 2) crowd[i].write("s"); }, 1000);
const crowded = { healthz: await timings("/healthz", 100), rock: await timings("/rock?seed=42&iterations=4", 100) };
const open = (await (await fetch(url + "/healthz")).json()).connections;
clearInterval(trickle);
crowd.forEach((s) => s.destroy());
console.log(JSON.stringify({ connections: Number(count), quiet, crowded, gate: open }));
