// The ES module of an npm test tool in tools/node_modules, whatever Node.js runs it: a CommonJS
// require.resolve picks a package's require entry, which on Debian's Node.js 18 cannot load the
// ES-only packages it depends on (glTF-Transform's property-graph).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const modules = path.join(path.dirname(fileURLToPath(import.meta.url)), '../../tools/node_modules');

export function importTool(name) {
  const dir = path.join(modules, name);
  const pkg = JSON.parse(fs.readFileSync(path.join(dir, 'package.json'), 'utf8'));
  const exported = pkg.exports?.['.']?.default;
  const entry = pkg.module || (typeof exported === 'object' ? exported.default : exported) || pkg.main;
  return import(pathToFileURL(path.join(dir, entry)).href);
}
