// Runs the Khronos glTF Validator over files; exits 1 if any has an error or a warning.
//   node tests/tools/validate_gltf.mjs a.glb b.gltf ...
import { createRequire } from 'node:module';
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../../tools/package.json'));
const validator = require('gltf-validator');

let failed = 0;
for (const file of process.argv.slice(2)) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 50,
    externalResourceFunction: () => Promise.reject(new Error('no external resources expected')),
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  const ok = numErrors === 0 && numWarnings === 0;
  if (!ok) failed++;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`);
  for (const m of messages) if (!ok || process.env.VERBOSE) console.log(`     [${m.severity}] ${m.code} ${m.pointer ?? ''}: ${m.message}`);
}
process.exit(failed ? 1 : 0);
