#!/usr/bin/env bash
# rockgen as a user runs it. Usage: cli_test.sh path/to/rockgen
set -euo pipefail
rockgen=$1
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Determinism across processes and through stdout.
"$rockgen" -q --seed 99 --iterations 5 -o "$dir/a.glb"
"$rockgen" -q --seed 99 --iterations 5 -o "$dir/b.glb"
"$rockgen" --seed 99 --iterations 5 --format glb -o - > "$dir/c.glb"
cmp "$dir/a.glb" "$dir/b.glb" || fail "two processes wrote different bytes"
cmp "$dir/a.glb" "$dir/c.glb" || fail "stdout differs from the file"
[ "$(head -c 4 "$dir/a.glb")" = "glTF" ] || fail "not a GLB"

# The format follows the extension.
"$rockgen" -q --seed 1 -o "$dir/r.obj"; head -1 "$dir/r.obj" | grep -q '^# rockd' || fail "obj header"
"$rockgen" -q --seed 1 -o "$dir/r.gltf"; grep -q '"asset"' "$dir/r.gltf" || fail "gltf json"

# --print-key: 16 hex digits and the canonical text; iterations=04 is iterations=4.
k1=$("$rockgen" --print-key --iterations 4 | cut -d' ' -f1)
k2=$("$rockgen" --print-key --iterations 04 | cut -d' ' -f1)
[[ $k1 =~ ^[0-9a-f]{16}$ ]] || fail "key format: $k1"
[ "$k1" = "$k2" ] || fail "equal meaning, different keys"

# Bad input: exit 2, one line on stderr naming the parameter, nothing written.
expect_error() {
  local param=$1; shift
  set +e; msg=$("$rockgen" "$@" -o "$dir/bad.glb" 2>&1 >/dev/null); rc=$?; set -e
  [ $rc -eq 2 ] || fail "exit $rc (want 2) for $*"
  [ "$(printf '%s\n' "$msg" | wc -l)" -eq 1 ] || fail "more than one line for $*: $msg"
  [[ $msg == *"$param"* ]] || fail "message does not name $param: $msg"
  [ ! -e "$dir/bad.glb" ] || fail "wrote a file for bad input $*"
}
expect_error iterations --iterations 9
expect_error seed --seed -3
expect_error growth --growth 2,1
expect_error base --base sphere
expect_error k --k inf
expect_error bogus --bogus 1
expect_error textures --textures 300
expect_error textures --textures 256 --format obj
expect_error textures --textures 256 --lods true --normals flat
set +e; "$rockgen" --seed 1 -o "$dir/rock.stl" 2>/dev/null; rc=$?; set -e
[ $rc -eq 2 ] || fail "unknown extension exit $rc"

# (grep -q on a pipe would close it early and fail the writer under pipefail: read it whole)
help=$("$rockgen" --help)
grep -q -- "--iterations" <<< "$help" || fail "--help lacks --iterations"
grep -q "0 … 8" <<< "$help" || fail "--help lacks ranges"
grep -q -- "--tessellation" <<< "$help" || fail "--help lacks the chip parameters"
grep -q -- "--preview" <<< "$help" || fail "--help lacks --preview"
grep -q -- "--textures" <<< "$help" || fail "--help lacks --textures"

# --textures N: the GLB carries three PNG maps, and says how the bake went.
msg=$("$rockgen" --seed 2 --iterations 3 --textures 256 -o "$dir/textured.glb" 2>&1)
[[ $msg == *"baked 256² maps"* ]] || fail "no bake line: $msg"
[ "$(grep -ao 'image/png' "$dir/textured.glb" | wc -l)" -eq 3 ] || fail "the textured GLB does not hold 3 PNG images"
# … and with --lods true, five levels that share them (one set of maps, TEXCOORD_0 on every level).
"$rockgen" -q --seed 2 --iterations 3 --textures 256 --lods true -o "$dir/textured-lods.glb"
[ "$(grep -ao 'image/png' "$dir/textured-lods.glb" | wc -l)" -eq 3 ] || fail "textured levels do not share 3 maps"
[ "$(grep -ao 'TEXCOORD_0' "$dir/textured-lods.glb" | wc -l)" -eq 5 ] || fail "not every level has TEXCOORD_0"
echo "rockgen CLI: all checks passed"
