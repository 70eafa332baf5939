// The importer matrix as a Markdown table, from the JSON lines of tests/tools/importers.mjs,
// tests/engines/blender_import.py and tests/engines/godot3_inspect.gd (scripts/engines).
//   node tests/tools/engines_table.mjs rows.jsonl
// Each cell: the verdict, then what the client made of the file (meshes drawn / triangles drawn,
// materials, images, levels of detail seen, the collider). A file is read right when the client
// draws one level of the rock, never the collider, with its material (and its three maps when
// textured), at its size, and makes a collision shape where it has a way to (Godot).
import fs from 'node:fs';
import { verdict } from './import_verdict.mjs';

const rows = fs.readFileSync(process.argv[2], 'utf8').split('\n').filter(Boolean).map((l) => JSON.parse(l));
const clients = ['babylon', 'three', 'gltf-transform', 'assimp', 'blender', 'godot3'].filter((c) => rows.some((r) => r.client === c));
const files = [...new Set(rows.map((r) => r.file))];

// What docs/engines.md says about the cells that are not right: the layout a client should ask
// for, or what the client does by design.
function documented(r, v) {
  if (v !== 'WRONG') return null;
  const name = r.file.replace(/\.glb$/, '');
  if (/^godot3-/.test(name) && r.client !== 'godot3') return 'not its layout: layout=godot3 is for Godot 3';
  if (r.client === 'godot3') return 'ask layout=godot3 (Godot 3 reads no OMI, MSFT_lod or compression)';
  if (r.client === 'blender' && /lods|everything/.test(name)) return 'every level an object _LODn (Blender has no LODs)';
  return null;
}

const cell = (r) => {
  let [v, why] = verdict(r);
  const note = r && documented(r, v);
  if (note) [v, why] = ['documented', note];
  if (!r || !r.loaded) return why ? `${v}: ${why.replace(/\|/g, '/').slice(0, 70)}` : v;
  const tris = r.drawn.reduce((a, d) => a + d.triangles, 0);
  const shapes = (r.shapes || []).map((s) => s.shape.replace('PolygonShape', '') + (s.points ? `(${s.points})` : '')).join('+');
  const detail = `${r.drawn.length}m/${tris}t ${r.materials}mat ${r.images}img L${r.lod_levels} c:${r.collider}${shapes ? ' ' + shapes : ''}`;
  return `${v}${why ? ' (' + why + ')' : ''}: ${detail}`;
};

console.log(`| output | ${clients.join(' | ')} |`);
console.log(`|---|${clients.map(() => '---').join('|')}|`);
for (const f of files) console.log(`| ${f.replace(/\.glb$/, '')} | ${clients.map((c) => cell(rows.find((r) => r.file === f && r.client === c))).join(' | ')} |`);
const counts = {};
for (const r of rows) {
  const v = verdict(r)[0];
  const shown = documented(r, v) ? 'documented' : v;
  counts[shown] = (counts[shown] || 0) + 1;
}
console.log(`\n${Object.entries(counts).map(([k, n]) => `${k}: ${n}`).join(', ')} (of ${rows.length} imports)`);
