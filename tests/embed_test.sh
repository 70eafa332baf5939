#!/usr/bin/env bash
# The core as a game server would use it: install it, build examples/embed against the install
# with find_package(rock), and compare its files with rockgen's, byte for byte.
# Usage: embed_test.sh BUILD_DIR SOURCE_DIR path/to/rockgen
set -euo pipefail
build=$1 source=$2 rockgen=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$build" --prefix "$dir/prefix" > /dev/null
[ -f "$dir/prefix/include/rock/params.hpp" ] || fail "headers not installed"
cmake -S "$source/examples/embed" -B "$dir/embed" -DCMAKE_PREFIX_PATH="$dir/prefix" -DCMAKE_BUILD_TYPE=Release > "$dir/configure.log" 2>&1 ||
  { cat "$dir/configure.log"; fail "examples/embed does not configure against the install"; }
cmake --build "$dir/embed" > "$dir/build.log" 2>&1 || { cat "$dir/build.log"; fail "examples/embed does not build"; }
embed=$dir/embed/embed
check() {  # check FILE-EXTENSION name=value…
  local ext=$1; shift
  local flags=()
  for a in "$@"; do flags+=("--${a%%=*}" "${a#*=}"); done
  "$embed" "$@" -o "$dir/embed.$ext" 2> /dev/null
  "$rockgen" -q "${flags[@]}" -o "$dir/rockgen.$ext"
  cmp -s "$dir/embed.$ext" "$dir/rockgen.$ext" || fail "embed $* -o x.$ext differs from rockgen"
}
check glb seed=5 iterations=5
check glb preset=lumpy seed=9
check obj method=chip seed=3 chips=6 rounds=2
check gltf preset=gem seed=1 normals=mix mix=0.3
"$embed" iterations=9 -o "$dir/x.glb" 2> "$dir/err" && fail "embed accepted iterations=9"
grep -q "iterations must be an integer in 0 … 8" "$dir/err" || fail "embed's error does not name iterations: $(cat "$dir/err")"
echo "embed: installed core builds with find_package(rock); 4 files byte-identical to rockgen's"
