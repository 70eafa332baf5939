// Sends N requests (CONC at a time) for PATH with {i} replaced by 0…N-1; prints a JSON line
// {statuses, cache (X-Cache-Status counts), ms, killed_at_ms, slowest_after_kill_ms}. With KILL_PID and KILL_AFTER in the environment,
// sends SIGKILL to that process once KILL_AFTER answers have arrived (fail-over under load).
//   node load.mjs BASE_URL PATH N CONC
const [base, path, n, conc] = process.argv.slice(2);
const killPid = Number(process.env.KILL_PID || 0), killAfter = Number(process.env.KILL_AFTER || -1);
const statuses = {}, cache = {};
let next = 0, done = 0, killedAt = null, slowestAfterKill = 0;
const start = performance.now();
async function worker() {
  while (next < Number(n)) {
    const i = next++;
    let status = "error";
    const sent = performance.now();
    try {
      const res = await fetch(base + path.replaceAll("{i}", String(i)));
      await res.arrayBuffer();
      status = res.status;
      const c = res.headers.get("x-cache-status") || "none";
      cache[c] = (cache[c] || 0) + 1;
    } catch (e) {
      status = "error";
    }
    statuses[status] = (statuses[status] || 0) + 1;
    // A request that was in flight at the kill, or sent after it: what fail-over cost it.
    if (killedAt !== null) slowestAfterKill = Math.max(slowestAfterKill, performance.now() - sent);
    if (++done === killAfter && killPid) {
      process.kill(killPid, "SIGKILL");
      killedAt = performance.now() - start;
    }
  }
}
await Promise.all(Array.from({ length: Number(conc) }, worker));
console.log(JSON.stringify({ statuses, cache, ms: Math.round(performance.now() - start), killed_at_ms: killedAt,
                              slowest_after_kill_ms: killedAt === null ? null : Math.round(slowestAfterKill) }));
