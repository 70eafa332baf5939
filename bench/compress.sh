#!/usr/bin/env bash
# compress=meshopt beside gltfpack (npm's gltfpack 1.3, the reference packer) on the same rock at
# the same position precision: gltfpack -cc -vp 16 (rockd quantizes positions to 16 bits, normals
# and tangents to 8). Prints each file's size, its JSON and binary chunks, and the ratio; checks
# that both files decode (glTF-Transform with meshoptimizer's decoder) to the same triangle count
# and that rockd's positions are within half a quantization step of the float file's, or exits 1.
#   bench/compress.sh [ROCKGEN]     (default build/bin/rockgen)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
rockgen=${1:-build/bin/rockgen}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
gltfpack=(node tools/node_modules/gltfpack/cli.js)
cases=("iterations=4" "iterations=5" "iterations=6" "iterations=7" "preset=talus" "preset=block" "textures=1024")
for c in "${cases[@]}"; do
  name=${c//=/-}
  args=(--seed 3 "--${c%%=*}" "${c#*=}")
  "$rockgen" "${args[@]}" -q -o "$work/$name.glb"
  "$rockgen" "${args[@]}" --compress meshopt -q -o "$work/$name-rockd.glb"
  "${gltfpack[@]}" -i "$work/$name.glb" -o "$work/$name-gltfpack.glb" -cc -vp 16 -km -kn >/dev/null
done
cd "$work"
node --input-type=module - "$root" "${cases[@]}" <<'JS'
import fs from 'node:fs';
const [root, ...cases] = process.argv.slice(2);
const { importTool } = await import(root + '/tests/tools/tool_import.mjs');
const { NodeIO } = await importTool('@gltf-transform/core');
const { ALL_EXTENSIONS } = await importTool('@gltf-transform/extensions');
const { MeshoptDecoder } = await importTool('meshoptimizer');
await MeshoptDecoder.ready;
const io = new NodeIO().registerExtensions(ALL_EXTENSIONS).registerDependencies({ 'meshopt.decoder': MeshoptDecoder });
const chunks = (file) => {
  const b = fs.readFileSync(file);
  const json = b.readUInt32LE(12);
  return { size: b.length, json, bin: b.readUInt32LE(20 + json) };
};
// Triangles and world-space positions of the scene's first mesh (node transforms applied).
const geometry = async (file) => {
  const doc = await io.read(file);
  let found = null;
  const visit = (node) => {
    if (!found && node.getMesh()) found = node;
    node.listChildren().forEach(visit);
  };
  doc.getRoot().listScenes()[0].listChildren().forEach(visit);
  const prim = found.getMesh().listPrimitives()[0];
  const m = found.getWorldMatrix();
  const pos = prim.getAttribute('POSITION');
  const points = [];
  for (let i = 0; i < pos.getCount(); ++i) {
    const [x, y, z] = pos.getElement(i, []);
    points.push([m[0] * x + m[4] * y + m[8] * z + m[12], m[1] * x + m[5] * y + m[9] * z + m[13], m[2] * x + m[6] * y + m[10] * z + m[14]]);
  }
  return { triangles: prim.getIndices().getCount() / 3, points };
};
let failed = 0;
console.log('| rock (seed 3) | triangles | rockd meshopt: file / JSON / binary | gltfpack -cc -vp 16: file / JSON / binary | file | binary | rockd max position error |');
console.log('| --- | --- | --- | --- | --- | --- | --- |');
for (const c of cases) {
  const name = c.replace('=', '-');
  const r = chunks(`${name}-rockd.glb`), g = chunks(`${name}-gltfpack.glb`);
  const [plain, ours, theirs] = await Promise.all([geometry(`${name}.glb`), geometry(`${name}-rockd.glb`), geometry(`${name}-gltfpack.glb`)]);
  if (ours.triangles !== plain.triangles || theirs.triangles !== plain.triangles) {
    console.error(`FAIL ${c}: triangles ${plain.triangles} / ${ours.triangles} / ${theirs.triangles}`);
    failed++;
  }
  // Each quantized position against the nearest float one (the orders differ: compress=meshopt
  // has its own GPU order), which must be within one quantization step (√3/2 at most).
  let extent = 0;
  for (let a = 0; a < 3; ++a) {
    let lo = Infinity, hi = -Infinity;
    for (const p of plain.points) { lo = Math.min(lo, p[a]); hi = Math.max(hi, p[a]); }
    extent = Math.max(extent, hi - lo);
  }
  const step = extent / 65534;
  const key = (p) => p.map((x) => Math.round(x / (4 * step))).join(',');
  const near = new Map(plain.points.map((p) => [key(p), p]));
  let worst = 0;
  for (const p of ours.points) {
    let best = Infinity;
    for (const dx of [-1, 0, 1]) for (const dy of [-1, 0, 1]) for (const dz of [-1, 0, 1]) {
      const k = p.map((x, a) => Math.round(x / (4 * step)) + [dx, dy, dz][a]).join(',');
      const q = near.get(k);
      if (q) best = Math.min(best, Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
    }
    worst = Math.max(worst, best);
  }
  if (!(worst <= step)) { console.error(`FAIL ${c}: position error ${worst} over one step ${step}`); failed++; }
  const pct = (a, b) => `${a > b ? '+' : ''}${(100 * (a / b - 1)).toFixed(1)} %`;
  console.log(`| ${c} | ${plain.triangles} | ${r.size} / ${r.json} / ${r.bin} | ${g.size} / ${g.json} / ${g.bin} | ${pct(r.size, g.size)} | ${pct(r.bin, g.bin)} | ${(worst / step).toFixed(2)} steps (step ${(step * 1000).toFixed(4)} mm) |`);
}
process.exit(failed ? 1 : 0);
JS
