#!/usr/bin/env bash
# Every glTF rockgen writes must pass the Khronos glTF Validator with 0 errors and 0 warnings.
# A sample across bases, iterations, normals, presets and sizes. Usage: gltf_validator_test.sh rockgen
set -euo pipefail
rockgen=$1
here=$(cd "$(dirname "$0")" && pwd)
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
n=0
for base in tetra octa icosa cube; do
  for it in 0 2 5; do
    for normals in smooth flat mix; do
      n=$((n + 1))
      ext=$([ $((n % 2)) -eq 0 ] && echo glb || echo gltf)
      "$rockgen" -q --seed $n --base $base --iterations $it --normals $normals -o "$dir/$base-$it-$normals.$ext"
    done
  done
done
for preset in boulder pebble chunky lumpy menhir gem block slab shard eroded; do
  "$rockgen" -q --preset $preset --seed 5 -o "$dir/$preset.glb"
done
for shape in equant disc rod blade; do  # proportions steered, creases split, every material
  "$rockgen" -q --shape $shape --seed 6 --crease 20 --material sandstone -o "$dir/shape-$shape.glb"
  "$rockgen" -q --method chip --shape $shape --seed 6 --material limestone -o "$dir/chip-shape-$shape.gltf"
done
# Game-ready files: every level of detail as MSFT_lod nodes, a collider node, both methods.
"$rockgen" -q --seed 3 --lods true --collider hull -o "$dir/game-hull.glb"
"$rockgen" -q --preset block --seed 3 --lods true --collider box --lod 1 -o "$dir/game-box.gltf"
"$rockgen" -q --preset lumpy --seed 3 --collider hull --hull_vertices 255 -o "$dir/game-255.glb"
for compress in quantize meshopt; do  # KHR_mesh_quantization, and EXT_meshopt_compression over it
  "$rockgen" -q --seed 4 --compress $compress -o "$dir/compress-$compress.glb"
  "$rockgen" -q --preset eroded --seed 4 --compress $compress --lods true --collider box -o "$dir/compress-game-$compress.gltf"
done
"$rockgen" -q --seed 8 --iterations 7 --size 1000 --roughness 0.25 -o "$dir/big.glb"          # 32-bit indices
"$rockgen" -q --seed 9 --size 0.01 --movement half --smoothing false --growth 0,2 -o "$dir/tiny.gltf"
for tess in subdivide earclip sharpest; do
  "$rockgen" -q --method chip --tessellation $tess --chips 8 --rounds 2 --seed 4 --normals mix -o "$dir/chip-$tess.gltf"
done
# Textured rocks at every size: UVs, tangents and the three baked PNG maps (needs the renderer).
if "$rockgen" --help 2>&1 | grep -q -- --preview; then
  n=0
  for size in 256 512 1024 2048; do
    n=$((n + 1))
    "$rockgen" -q --seed $n --iterations 3 --textures $size -o "$dir/textures-$size.glb"
  done
  "$rockgen" -q --preset block --seed 2 --textures 256 --compress quantize -o "$dir/textures-quantize.gltf"
  "$rockgen" -q --preset eroded --seed 2 --textures 256 --compress meshopt --collider hull -o "$dir/textures-meshopt.glb"
  "$rockgen" -q --seed 2 --textures 256 --normals flat --lod 2 --material sandstone -o "$dir/textures-flat-lod.glb"
  "$rockgen" -q --preset lumpy --seed 3 --textures 256 --lods true --collider hull -o "$dir/textures-lods.glb"
fi
node "$here/tools/validate_gltf.mjs" "$dir"/*.glb "$dir"/*.gltf
