// A client that reads its answer at a steady, slow pace, as a phone on a poor link would: it asks
// for PATH once on a raw connection and takes KBPS kilobytes a second (in 50 ms steps) until the
// answer is whole or the server closes. Prints {status, length, body, seconds, whole}; exits 1
// unless the whole body (Content-Length bytes) arrived.
//   node slow_reader.mjs HOST PORT PATH KBPS [STOP_AFTER]
// With STOP_AFTER, it closes the connection after that many bytes instead (and exits 0).
import net from 'node:net';

const [host, port, path, kbps, stopAfter] = process.argv.slice(2);
const perStep = Math.max(1, Math.round((Number(kbps) * 1024) / 20));
const socket = net.connect({ host, port: Number(port) }, () =>
  socket.write(`GET ${path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n`));
socket.pause();
const chunks = [];
let received = 0, budget = 0;
const started = performance.now();
// The budget carries over: a read larger than one step's share pauses the reader for as many
// steps as it took, so the pace holds on average whatever size Node's reads come in.
const step = setInterval(() => {
  budget = Math.min(budget + perStep, perStep);
  if (budget > 0) socket.resume();
}, 50);
socket.on('data', (d) => {
  chunks.push(d);
  received += d.length;
  budget -= d.length;
  if (stopAfter && received >= Number(stopAfter)) {
    socket.destroy();
    console.log(JSON.stringify({ received }));
    process.exit(0);
  }
  if (budget <= 0) socket.pause();
});
const finish = () => {
  clearInterval(step);
  const data = Buffer.concat(chunks);
  const end = data.indexOf('\r\n\r\n');
  const head = end < 0 ? '' : data.subarray(0, end).toString('latin1');
  const status = Number((/^HTTP\/1\.1 (\d{3})/.exec(head) || [])[1] || 0);
  const length = Number((/\r\ncontent-length: *(\d+)/i.exec(head) || [])[1] || -1);
  const body = end < 0 ? 0 : data.length - end - 4;
  const whole = status === 200 && body === length;
  console.log(JSON.stringify({ status, length, body, seconds: +((performance.now() - started) / 1000).toFixed(1), whole }));
  process.exit(whole ? 0 : 1);
};
socket.on('end', finish);
socket.on('error', finish);
