// Writes the parameter tables of docs/parameters.md and api/openapi.yaml from the schema itself
// (`rockd --print-params`, the same JSON as GET /params.json), between marker lines:
//   docs/parameters.md <!-- schema:NAME -->           …  <!-- /schema:NAME -->
//   api/openapi.yaml  # schema:NAME (generated …)     …  # /schema:NAME
//
//   scripts/schema-docs [path/to/rockd]          rewrite the blocks
//   scripts/schema-docs --check [path/to/rockd]  exit 1 if any block differs (a test runs this)
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const check = args[0] === '--check';
if (check) args.shift();
const rockd = args[0] || path.join(root, 'build/bin/rockd');
const schema = JSON.parse(execFileSync(rockd, ['--print-params'], { encoding: 'utf8' }));

// ---- docs/parameters.md: Markdown tables ---------------------------------------------------------------
const code = (s) => '`' + s + '`';
function values(p) {
  if (p.type === 'enum') return p.values.map(code).join(' ');
  if (p.type === 'boolean') return '`true` `false`';
  if (p.type === 'color') return '`rrggbb`, `rrggbbaa` or `transparent`';
  if (p.type === 'pair') return `${code('lo,hi')} within ${p.minimum} … ${p.maximum}`;
  if (p.type === 'triple') return `${code('x,y,z')}, each ${p.minimum} … ${p.maximum}`;
  return p.bound ? `${p.minimum} … ${p.bound}` : `${p.minimum} … ${p.maximum}`;
}
function meaning(p) {
  let s = p.help.replaceAll('|', '\\|');
  if (p.only_when) s += ` (only with ${code(p.only_when.param + (p.only_when.not ? '≠' : '=') + p.only_when.value)})`;
  if (!p.in_key && p.name !== 'preset') s += '; not part of the key';
  return s;
}
function markdownTable(rows) {
  const lines = ['| name | values | default | meaning |', '| --- | --- | --- | --- |'];
  for (const p of rows) lines.push(`| ${code(p.name)} | ${values(p)} | ${p.default_text === 'none' ? '—' : code(p.default_text)} | ${meaning(p)} |`);
  return lines.join('\n');
}
const both = (p) => p.methods.length === 2;
const only = (m) => (p) => p.methods.length === 1 && p.methods[0] === m;
const presets = ['| preset | sets | what it is |', '| --- | --- | --- |'];
for (const p of schema.presets) {
  const sets = Object.entries(p.settings).map(([k, v]) => code(`${k}=${Array.isArray(v) ? v.join(',') : v}`)).join(' ');
  presets.push(`| ${code(p.name)} | ${sets} | ${p.help} |`);
}
const markdownBlocks = {
  'common': markdownTable(schema.mesh.filter(both)),
  'inflate': markdownTable(schema.mesh.filter(only('inflate'))),
  'chip': markdownTable(schema.mesh.filter(only('chip'))),
  'preview': markdownTable(schema.preview),
  'presets': presets.join('\n'),
};

// ---- OpenAPI: components.parameters and the routes' parameter lists ------------------------
const yamlString = (s) => "'" + String(s).replaceAll("'", "''") + "'";
function openapiSchema(p) {
  const s = {};
  const patterns = { pair: '^[^,]+,[^,]+$', triple: '^[^,]+,[^,]+,[^,]+$', color: '^(#?[0-9a-fA-F]{6}([0-9a-fA-F]{2})?|transparent)$' };
  if (p.type === 'integer') Object.assign(s, { type: 'integer', minimum: p.minimum, maximum: p.maximum });
  else if (p.type === 'number') Object.assign(s, { type: 'number', minimum: p.minimum, maximum: p.maximum });
  else if (p.type === 'boolean') s.type = 'boolean';
  else if (p.type === 'enum') Object.assign(s, { type: 'string', enum: p.values });
  else Object.assign(s, { type: 'string', pattern: patterns[p.type] });
  if ('default' in p) s.default = Array.isArray(p.default) ? p.default.join(',') : p.default;
  const flow = Object.entries(s).map(([k, v]) => {
    if (Array.isArray(v)) return `${k}: [${v.join(', ')}]`;
    if (k === 'pattern' || (typeof v === 'string' && k === 'default')) return `${k}: ${yamlString(v)}`;
    return `${k}: ${v}`;
  });
  return `{${flow.join(', ')}}`;
}
function openapiParameter(p) {
  let d = p.help;
  if (p.type === 'pair' || p.type === 'triple') d = `${values(p).replaceAll('`', '"')}: ${d}`;
  if (p.bound) d += `; at most ${p.bound}, and ${p.bound} when absent`;
  if (p.methods.length === 1) d = `method=${p.methods[0]}: ${d}`;
  if (p.only_when) d += ` (only with ${p.only_when.param}${p.only_when.not ? '≠' : '='}${p.only_when.value})`;
  if (!p.in_key && p.name !== 'preset') d += '; not part of the key';
  return [`    ${p.name}:`, `      name: ${p.name}`, '      in: query', `      description: ${yamlString(d)}`,
          `      schema: ${openapiSchema(p)}`, `      x-rock-methods: [${p.methods.join(', ')}]`,
          `      x-rock-in-key: ${p.in_key}`].join('\n');
}
const refs = (rows, indent) => rows.map((p) => `${' '.repeat(indent)}- $ref: '#/components/parameters/${p.name}'`).join('\n');
const meshRows = schema.mesh, previewRows = schema.preview;
const openapiBlocks = {
  'parameters': [...meshRows, ...previewRows].map(openapiParameter).join('\n'),
  'mesh-refs': refs(meshRows, 8),
  'json-refs': refs(meshRows, 8),
  'preview-refs': refs([...meshRows.filter((p) => p.name !== 'format'), ...previewRows], 8),
};

// ---- Rewrite or check ----------------------------------------------------------------------
let stale = [];
function fill(file, blocks, open, close) {
  const full = path.join(root, file);
  const text = readFileSync(full, 'utf8');
  let out = text;
  for (const [name, body] of Object.entries(blocks)) {
    const re = new RegExp(`(${open(name)}[^\\n]*\\n)([\\s\\S]*?)(\\n[ \\t]*${close(name)})`);
    if (!re.test(out)) { console.error(`${file}: no block '${name}'`); process.exit(2); }
    out = out.replace(re, (_, a, __, c) => a + body + c);
  }
  if (out === text) return;
  if (check) stale.push(file);
  else { writeFileSync(full, out); console.log(`schema-docs: wrote ${file}`); }
}
const esc = (s) => s.replace(/[.*+?^${}()|[\]\\/]/g, '\\$&');
fill('docs/parameters.md', markdownBlocks, (n) => esc(`<!-- schema:${n} -->`), (n) => esc(`<!-- /schema:${n} -->`));
fill('api/openapi.yaml', openapiBlocks, (n) => `[ \\t]*${esc(`# schema:${n}`)}`, (n) => esc(`# /schema:${n}`));
if (stale.length) {
  console.error(`schema-docs: ${stale.join(', ')} differ from the parameter schema; run scripts/schema-docs`);
  process.exit(1);
}
