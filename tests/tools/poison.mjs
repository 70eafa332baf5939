// The targeted cache-poisoning attack of issue 21, through nginx in front of rockd replicas.
// For each victim URL: carrier requests whose bodies are whole requests (a Content-Length body on
// GET, a chunked body on GET, POST, OPTIONS and DELETE bodies) go through the edge at once, and
// the victim is asked 50 ms later. If a replica parsed a body as a request on a kept-alive
// upstream connection, the victim's answer would be the smuggled request's, and nginx would cache
// it under the victim's URL. Then every victim is read back through the edge (a cache HIT) and
// compared with the replica's own bytes for that URL.
//   node poison.mjs EDGE_URL REPLICA_URL VICTIMS   prints a JSON line; exits 1 on any poisoned URL
import net from 'node:net';

const [edge, replica, victims] = process.argv.slice(2);
const { hostname, port } = new URL(edge);
// The smuggled request is slow (a fresh rock at iterations 6), so that its answer would arrive
// after the carrier's, when nginx has put the upstream connection back in its keep-alive pool.
const smuggled = (n) => `GET /rock.json?seed=${7000000 + n}&iterations=6 HTTP/1.1\r\nHost: x\r\n\r\n`;
const length = (n) => Buffer.byteLength(smuggled(n));
const carriers = [
  (n) => `GET /healthz?c=${n} HTTP/1.1\r\nHost: x\r\nContent-Length: ${length(n)}\r\n\r\n${smuggled(n)}`,
  (n) => `GET /healthz?c=${n} HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n${length(n).toString(16)}\r\n${smuggled(n)}\r\n0\r\n\r\n`,
  (n) => `POST /rock?c=${n} HTTP/1.1\r\nHost: x\r\nContent-Length: ${length(n)}\r\n\r\n${smuggled(n)}`,
  (n) => `OPTIONS /rock?c=${n} HTTP/1.1\r\nHost: x\r\nContent-Length: ${length(n)}\r\n\r\n${smuggled(n)}`,
  (n) => `DELETE /rock.json?c=${n} HTTP/1.1\r\nHost: x\r\nContent-Length: ${length(n)}\r\n\r\n${smuggled(n)}`,
  (n) => `GET /rock.json?c=${n} HTTP/1.1\r\nHost: x\r\nContent-Length: ${length(n)}\r\n\r\n${smuggled(n)}`,
];

// Sends raw bytes to the edge and waits for its answer (or a second). The client keeps its side
// open: a client that half-closes makes nginx drop the upstream connection, which hides the attack.
function raw(bytes) {
  return new Promise((resolve) => {
    const s = net.connect({ host: hostname, port: Number(port) }, () => s.write(bytes));
    let t = setTimeout(() => s.destroy(), 1000);
    s.on('data', () => {
      clearTimeout(t);
      t = setTimeout(() => s.destroy(), 100);
    });
    s.on('close', () => {
      clearTimeout(t);
      resolve();
    });
    s.on('error', () => {});
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const body = async (url) => {
  const res = await fetch(url);
  return { status: res.status, type: res.headers.get('content-type'), cache: res.headers.get('x-cache-status'), bytes: Buffer.from(await res.arrayBuffer()) };
};

const poisoned = [];
let carried = 0;
for (let v = 0; v < Number(victims); v++) {
  const path = `/rock?seed=${900 + v}&iterations=2`;
  const attacks = [];
  for (let round = 0; round < 2; round++)
    for (const carrier of carriers) attacks.push(raw(carrier(carried++)));
  await sleep(50);
  const first = await body(edge + path);
  await Promise.all(attacks);
  const again = await body(edge + path);  // what the edge's cache now holds for the victim
  const truth = await body(replica + path);
  for (const [what, got] of [['first', first], ['cached', again]])
    if (got.status !== 200 || got.type !== 'model/gltf-binary' || !got.bytes.equals(truth.bytes))
      poisoned.push({ path, what, status: got.status, type: got.type, bytes: got.bytes.length, cache: got.cache });
}
console.log(JSON.stringify({ victims: Number(victims), carriers: carried, poisoned }));
process.exit(poisoned.length ? 1 : 0);
