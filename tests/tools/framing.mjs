// HTTP/1.1 framing over raw sockets: each case sends bytes a client (or an attacker) might send on
// one connection and records every response that comes back, its status, and whether the server
// closed the connection. One request, one answer: a byte a client sent is never another request.
//   node framing.mjs HOST PORT            one JSON line per case
//   node framing.mjs HOST PORT --check    exits 1 unless rockd's expected answers came (tests)
//   node framing.mjs HOST PORT --markdown a table row per case (docs/operations.md, beside nginx)
// The cases ask only for /healthz, /metrics and /openapi.yaml, so that a static server (nginx over
// files of the same names, bench/framing.sh) can answer the same bytes.
import net from 'node:net';

const [host, port, mode] = process.argv.slice(2);
const H = 'Host: x\r\n';
const smuggled = 'GET /metrics HTTP/1.1\r\nHost: x\r\n\r\n';
const len = (s) => Buffer.byteLength(s);

// name, bytes, rockd's statuses in order, whether rockd closes after them, and a note.
const cases = [
  ['plain GET', `GET /healthz HTTP/1.1\r\n${H}\r\n`, [200], false],
  ['two pipelined GETs', `GET /healthz HTTP/1.1\r\n${H}\r\nGET /healthz HTTP/1.1\r\n${H}\r\n`, [200, 200], false],
  ['empty line before the request', `\r\nGET /healthz HTTP/1.1\r\n${H}\r\n`, [200], false],
  ['GET with a Content-Length body holding a request', `GET /healthz HTTP/1.1\r\n${H}Content-Length: ${len(smuggled)}\r\n\r\n${smuggled}`, [400], true],
  ['GET with a chunked body holding a request', `GET /healthz HTTP/1.1\r\n${H}Transfer-Encoding: chunked\r\n\r\n${len(smuggled).toString(16)}\r\n${smuggled}\r\n0\r\n\r\n`, [400], true],
  ['HEAD with a body holding a request', `HEAD /healthz HTTP/1.1\r\n${H}Content-Length: ${len(smuggled)}\r\n\r\n${smuggled}`, [400], true],
  ['POST with a body holding a request', `POST /healthz HTTP/1.1\r\n${H}Content-Length: ${len(smuggled)}\r\n\r\n${smuggled}`, [405], true],
  ['PUT with a chunked body', `PUT /healthz HTTP/1.1\r\n${H}Transfer-Encoding: chunked\r\n\r\n${len(smuggled).toString(16)}\r\n${smuggled}\r\n0\r\n\r\n`, [405], true],
  ['DELETE with a body', `DELETE /healthz HTTP/1.1\r\n${H}Content-Length: ${len(smuggled)}\r\n\r\n${smuggled}`, [405], true],
  ['OPTIONS with a body', `OPTIONS /healthz HTTP/1.1\r\n${H}Content-Length: ${len(smuggled)}\r\n\r\n${smuggled}`, [204], true],
  ['TRACE', `TRACE /healthz HTTP/1.1\r\n${H}\r\n${smuggled}`, [405], true],
  ['CONNECT', `CONNECT x:443 HTTP/1.1\r\n${H}\r\n${smuggled}`, [405], true],
  ['unknown method', `BREW /healthz HTTP/1.1\r\n${H}\r\n${smuggled}`, [501], true],
  ['lowercase method', `get /healthz HTTP/1.1\r\n${H}\r\n${smuggled}`, [501], true],
  ['HTTP/1.2, then header lines that form a request', `GET /healthz HTTP/1.2\r\n${smuggled}`, [505], true],
  ['HTTP/2.0 request line', `GET /healthz HTTP/2.0\r\n${H}\r\n${smuggled}`, [505], true],
  ['malformed version', `GET /healthz HTTP/1.1x\r\n${H}\r\n${smuggled}`, [400], true],
  ['tab in the request line', `GET\t/healthz HTTP/1.1\r\n${H}\r\n${smuggled}`, [400], true],
  ['two spaces in the request line', `GET  /healthz HTTP/1.1\r\n${H}\r\n${smuggled}`, [400], true],
  ['NUL in the request line', `GET /healthz\0 HTTP/1.1\r\n${H}\r\n${smuggled}`, [400], true],
  ['two different Content-Lengths', `GET /healthz HTTP/1.1\r\n${H}Content-Length: 0\r\nContent-Length: ${len(smuggled)}\r\n\r\n${smuggled}`, [400], true],
  ['two equal Content-Lengths', `GET /healthz HTTP/1.1\r\n${H}Content-Length: 0\r\nContent-Length: 0\r\n\r\n${smuggled}`, [400], true],
  ['Content-Length as a list', `GET /healthz HTTP/1.1\r\n${H}Content-Length: 0, 0\r\n\r\n${smuggled}`, [400], true],
  ['Content-Length with a sign', `GET /healthz HTTP/1.1\r\n${H}Content-Length: +0\r\n\r\n${smuggled}`, [400], true],
  ['Content-Length and Transfer-Encoding', `POST /healthz HTTP/1.1\r\n${H}Content-Length: 4\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n${smuggled}`, [400], true],
  ['space before the colon of Transfer-Encoding', `POST /healthz HTTP/1.1\r\n${H}Transfer-Encoding : chunked\r\n\r\n0\r\n\r\n${smuggled}`, [400], true],
  ['Transfer-Encoding not ending in chunked', `POST /healthz HTTP/1.1\r\n${H}Transfer-Encoding: chunked, identity\r\n\r\n0\r\n\r\n${smuggled}`, [400], true],
  ['Transfer-Encoding: gzip, chunked', `POST /healthz HTTP/1.1\r\n${H}Transfer-Encoding: gzip, chunked\r\n\r\n0\r\n\r\n${smuggled}`, [501], true],
  ['Transfer-Encoding in HTTP/1.0', `POST /healthz HTTP/1.0\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n${smuggled}`, [400], true],
  ['folded Content-Length', `GET /healthz HTTP/1.1\r\n${H}Content-Length:\r\n ${len(smuggled)}\r\n\r\n${smuggled}`, [400], true],
  ['obs-fold in any field', `GET /healthz HTTP/1.1\r\n${H}X-A: a\r\n b\r\n\r\n`, [400], true],
  ['empty field name', `GET /healthz HTTP/1.1\r\n${H}: x\r\n\r\n`, [400], true],
  ['NUL in a field', `GET /healthz HTTP/1.1\r\n${H}X-A: a\0b\r\n\r\n`, [400], true],
  ['bare CR in a field', `GET /healthz HTTP/1.1\r\n${H}X-A: a\rb\r\n\r\n`, [400], true],
  ['no Host in HTTP/1.1', `GET /healthz HTTP/1.1\r\n\r\n`, [400], true],
  ['two Host fields', `GET /healthz HTTP/1.1\r\n${H}Host: y\r\n\r\n`, [400], true],
  ['Host with a space', `GET /healthz HTTP/1.1\r\nHost: a b\r\n\r\n`, [400], true],
  ['Connection: Close', `GET /healthz HTTP/1.1\r\n${H}Connection: Close\r\n\r\n${smuggled}`, [200], true],
  ['Connection: keep-alive, close', `GET /healthz HTTP/1.1\r\n${H}Connection: keep-alive, close\r\n\r\n${smuggled}`, [200], true],
  ['HTTP/1.0 without keep-alive', `GET /healthz HTTP/1.0\r\n\r\n`, [200], true],
  ['HTTP/1.0 with keep-alive', `GET /healthz HTTP/1.0\r\nConnection: keep-alive\r\n\r\n`, [200], false],
  ['absolute-form target', `GET http://x/healthz HTTP/1.1\r\n${H}\r\n`, [200], false],
  ['absolute-form with a query only', `GET http://x?a=1 HTTP/1.1\r\n${H}\r\n`, [200], false],
  ['Range: one range', `GET /openapi.yaml HTTP/1.1\r\n${H}Range: bytes=0-10\r\n\r\n`, [200], false],
  ['Range: 2,000 ranges', `GET /openapi.yaml HTTP/1.1\r\n${H}Range: bytes=${Array(2000).fill('0-').join(',')}\r\n\r\n`, [200], false],
  ['Expect: 100-continue without a body', `GET /healthz HTTP/1.1\r\n${H}Expect: 100-continue\r\n\r\n`, [200], false],
  ['request target of 64 KiB', `GET /healthz?${'a'.repeat(65536)} HTTP/1.1\r\n${H}\r\n`, [414], true],
  ['header line of 9 KiB', `GET /healthz HTTP/1.1\r\n${H}X-Big: ${'a'.repeat(9216)}\r\n\r\n`, [431], true],
  ['TLS ClientHello', '\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03' + 'r'.repeat(32), [400], true],
  ['CR-only line ends', `GET /healthz HTTP/1.1\r${H.replace('\n', '')}\r`, [400], true],
  ['%00 in a path', `GET /healthz%00.html HTTP/1.1\r\n${H}\r\n`, [404], false],
];

// Sends one case on a fresh connection; collects until the server closes or 1.5 s pass quietly.
function run(bytes) {
  return new Promise((resolve) => {
    const socket = net.connect({ host, port: Number(port) });
    const chunks = [];
    let closed = false, reset = false, timer;
    const started = performance.now();
    const done = () => {
      clearTimeout(timer);
      socket.destroy();
      resolve({ data: Buffer.concat(chunks), closed, reset, ms: Math.round(performance.now() - started) });
    };
    const quiet = () => {
      clearTimeout(timer);
      timer = setTimeout(done, 1500);
    };
    socket.on('connect', () => {
      socket.write(Buffer.from(bytes, 'latin1'));
      quiet();
    });
    socket.on('data', (d) => {
      chunks.push(d);
      quiet();
    });
    socket.on('end', () => {
      closed = true;
      done();
    });
    socket.on('error', (e) => {
      closed = true;
      reset = e.code === 'ECONNRESET';
      done();
    });
  });
}

// The responses in the bytes, framed by their Content-Length (HEAD and 1xx, 204, 304 have none).
function responses(data, method) {
  const out = [];
  let at = 0;
  while (at < data.length) {
    const end = data.indexOf('\r\n\r\n', at);
    if (end < 0) {
      out.push({ status: 'garbage', headers: {} });
      break;
    }
    const lines = data.subarray(at, end).toString('latin1').split('\r\n');
    const m = /^HTTP\/1\.[01] (\d{3})/.exec(lines[0]);
    if (!m) {
      out.push({ status: 'garbage', headers: {} });
      break;
    }
    const headers = {};
    for (const l of lines.slice(1)) {
      const c = l.indexOf(':');
      headers[l.slice(0, c).toLowerCase()] = l.slice(c + 1).trim();
    }
    const status = Number(m[1]);
    const bodyless = method === 'HEAD' || status < 200 || status === 204 || status === 304;
    const length = bodyless ? 0 : Number(headers['content-length'] || 0);
    out.push({ status, headers, body: length, whole: end + 4 + length <= data.length });
    at = end + 4 + length;
  }
  return out;
}

let failures = 0;
if (mode === '--markdown') {
  console.log('| case | statuses | connection |');
  console.log('| --- | --- | --- |');
}
for (const [name, bytes, statuses, closes] of cases) {
  const got = await run(bytes);
  const method = bytes.trimStart().split(' ')[0];
  const rs = responses(got.data, method);
  const seen = rs.map((r) => r.status);
  const state = got.reset ? 'reset' : got.closed ? 'closed' : 'open';
  const problems = [];
  if (JSON.stringify(seen) !== JSON.stringify(statuses)) problems.push(`statuses ${JSON.stringify(seen)}, expected ${JSON.stringify(statuses)}`);
  if (closes !== got.closed || got.reset) problems.push(`connection ${state}, expected ${closes ? 'closed' : 'open'}`);
  for (const r of rs) {
    if (r.headers['content-range'] || r.headers['accept-ranges']) problems.push('a range header in the answer');
    if (r.status === 206) problems.push('a partial answer');
    if (r.whole === false) problems.push('an answer cut short');
  }
  if (closes && got.ms > 1000) problems.push(`closed after ${got.ms} ms, not at once`);
  if (mode === '--markdown') {
    console.log(`| ${name} | ${seen.join(', ') || 'none'} | ${state} |`);
  } else {
    console.log(JSON.stringify({ case: name, statuses: seen, connection: state, ms: got.ms, problems }));
  }
  if (problems.length) failures++;
}
if (mode === '--check') {
  console.log(`${cases.length - failures} of ${cases.length} cases as expected`);
  process.exit(failures ? 1 : 0);
}
