// Floods a running rockd with distinct rocks, OBJ bodies, previews and /rock.json at once, and
// samples its resident memory (/proc/PID/statm) throughout. Prints one JSON line; exits 1 when the
// peak passes budget + overhead or an answer is neither 200 nor 503 (503 is the overload answer).
//   node memory_flood.mjs URL PID BUDGET_MB OVERHEAD_MB
import { readFileSync } from "node:fs";

const [url, pid, budgetMb, overheadMb] = process.argv.slice(2);
const pageBytes = 4096;
const rss = () => Number(readFileSync(`/proc/${pid}/statm`, "utf8").split(" ")[1]) * pageBytes;

// BIG=7 makes the OBJ bodies and previews iterations 7 (327,680 triangles; the default server
// allows them): the heaviest work rockd admits, for bench/RESULTS.md's default-budget figure.
const big = process.env.BIG || "6";
// SKIP=obj,preview leaves those kinds out (glb, obj, preview, json, gltf): which kind makes a peak.
const skip = new Set((process.env.SKIP || "").split(",").filter(Boolean));
// MIX=heavy is issue 21's flood instead: only the most expensive kinds (iterations-7 OBJ, textured
// GLBs at 1024 px with and without levels of detail, 2048² previews, glTF), all distinct; with
// CONC=64 (connections at once; default 8).
const heavy = process.env.MIX === "heavy";
const conc = Number(process.env.CONC || 8);
const jobs = [];
const add = (kind, n, path) => { if (!skip.has(kind)) for (let i = 0; i < n; ++i) jobs.push(path(i)); };
if (heavy) {
  add("obj", 48, (i) => `/rock?iterations=7&format=obj&seed=${5000 + i}`);
  add("glb", 24, (i) => `/rock?iterations=5&textures=1024&seed=${6000 + i}`);
  add("glb", 24, (i) => `/rock?iterations=5&textures=1024&lods=true&seed=${7000 + i}`);
  add("preview", 24, (i) => `/rock/preview.png?iterations=6&width=2048&height=2048&seed=${8000 + i}`);
  add("gltf", 24, (i) => `/rock?iterations=6&format=gltf&seed=${9000 + i}`);
} else {
  add("glb", 300, (i) => `/rock?iterations=5&seed=${i}`);
  add("obj", 40, (i) => `/rock?iterations=${big}&format=obj&seed=${1000 + i}`);
  add("preview", 30, (i) => `/rock/preview.png?iterations=${big === "6" ? 5 : big}&width=256&height=256&seed=${2000 + i}`);
  add("json", 20, (i) => `/rock.json?iterations=4&seed=${3000 + i}`);
  add("gltf", 20, (i) => `/rock?iterations=6&format=gltf&seed=${4000 + i}`);
}
// Interleave the kinds, deterministically.
jobs.sort((a, b) => (a.length * 7919 + a.charCodeAt(a.length - 1)) % 97 - (b.length * 7919 + b.charCodeAt(b.length - 1)) % 97);

let peak = rss();
const start = peak;
const sampler = setInterval(() => { peak = Math.max(peak, rss()); }, 5);
const statuses = {};
let next = 0;
async function worker() {
  while (next < jobs.length) {
    const path = jobs[next++];
    const res = await fetch(url + path, { headers: { "Accept-Encoding": "gzip" } });
    await res.arrayBuffer();
    statuses[res.status] = (statuses[res.status] || 0) + 1;
  }
}
await Promise.all(Array.from({ length: conc }, worker));
clearInterval(sampler);
peak = Math.max(peak, rss());
// At rest: what the process keeps once the flood is over (housekeeping trims freed heap).
await new Promise((r) => setTimeout(r, Number(process.env.REST_MS || 0)));
const limit = (Number(budgetMb) + Number(overheadMb)) * 2 ** 20;
const health = await (await fetch(url + "/healthz")).json();
const report = { requests: jobs.length, statuses, start_mib: start / 2 ** 20, peak_mib: +(peak / 2 ** 20).toFixed(1),
                 limit_mib: limit / 2 ** 20, end_mib: +(rss() / 2 ** 20).toFixed(1), memory: health.memory };
console.log(JSON.stringify(report));
const bad = Object.keys(statuses).filter((s) => s !== "200" && s !== "503");
if (peak > limit || bad.length || !health.memory || !(health.memory.resident > 0)) process.exit(1);
