#!/usr/bin/env bash
# Real importers on rockd's game package (issue 25): Babylon.js and three.js in Chromium,
# glTF-Transform in Node, assimp from Debian. Each must read every file right (one level drawn,
# the collider hidden, the body's node kept, the maps there) or, where it cannot read the
# compression, refuse it loudly; never draw it wrong. scripts/engines adds Blender and Godot 3.
#   tests/importers_test.sh ROCKGEN
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
rockgen=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

make() { local name=$1; shift; "$rockgen" "$@" -q -o "$name.glb"; }
make plain --seed 2
make lods --seed 2 --lods true
make collider-hull --seed 2 --collider hull
make collider-box --seed 2 --collider box
make textures-256 --seed 2 --textures 256
make quantize --seed 2 --compress quantize
make meshopt --seed 2 --compress meshopt
make everything --seed 2 --lods true --collider box --textures 256 --compress meshopt
make godot3-box --seed 2 --layout godot3 --collider box
make preset-talus --preset talus --seed 4 --lods true --collider hull

node "$here/tools/importers.mjs" --clients babylon,three,gltf-transform,assimp ./*.glb 2>/dev/null >rows.jsonl
node --input-type=module - rows.jsonl "$here/tools/import_verdict.mjs" <<'JS'
import fs from 'node:fs';
const [rowsFile, verdictModule] = process.argv.slice(2);
const { verdict } = await import(verdictModule);
const rows = fs.readFileSync(rowsFile, 'utf8').split('\n').filter(Boolean).map((l) => JSON.parse(l));
let failed = 0;
const expect = (ok, what) => { if (!ok) { console.error('FAIL: ' + what); failed++; } };
// assimp 5.2 reads neither KHR_mesh_quantization nor EXT_meshopt_compression; it must say so.
const assimpRefuses = /quantize|meshopt|everything/;
for (const r of rows) {
  const [v, why] = verdict(r);
  const want = r.client === 'assimp' && assimpRefuses.test(r.file) ? 'refused' : 'right';
  // godot3's collider is a drawn mesh by design (Godot 3 hides it on import): every other client draws it.
  if (/godot3/.test(r.file)) { expect(r.loaded && r.collider === 'drawn', `${r.client} ${r.file}: ${why}`); continue; }
  expect(v === want, `${r.client} ${r.file}: ${v} (${why}), expected ${want}`);
  if (r.loaded) expect(r.body, `${r.client} ${r.file}: the root node with the rigid body is gone`);
}
// Babylon honours MSFT_lod: one level at a time, LOD0 once everything has loaded.
for (const r of rows.filter((x) => x.client === 'babylon' && /lods|everything|talus/.test(x.file)))
  expect(r.drawn.length === 1 && /_LOD0$/.test(r.drawn[0].name), `babylon ${r.file}: draws ${JSON.stringify(r.drawn)}`);
const clients = new Set(rows.map((r) => r.client));
expect(clients.size === 4 && rows.length === 40, `${rows.length} rows from ${[...clients]}`);
if (failed) process.exit(1);
console.log(`importers: ${rows.length} imports read right or refused loudly`);
JS

# A layout that cannot be read right is refused before any work, naming the parameter.
for bad in "--lods true" "--compress quantize"; do
  # shellcheck disable=SC2086
  if out=$("$rockgen" --layout godot3 $bad -q -o x.glb 2>&1); then echo "FAIL: layout=godot3 $bad accepted"; exit 1; fi
  grep -q "layout=godot3" <<<"$out" || { echo "FAIL: layout=godot3 $bad: $out"; exit 1; }
done
echo "importers: ok"
