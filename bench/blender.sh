#!/usr/bin/env bash
# bench/blender.sh [RUNS] [SEEDS] — rockgen against Blender's own Rock Generator (the
# add_mesh_rocks operator of the add_mesh_extra_objects add-on that Debian's blender ships), per
# triangle, measured in the same run on the same machine.
#
#   apt-get install blender python3-numpy   # not in scripts/bootstrap: ~400 MB for this one table
#   bench/blender.sh 11 3                   # after scripts/build; prints a Markdown table
#
# Blender's side is timed inside Blender (bench/blender_rocks.py: the operator and the
# evaluation of its modifier stack to the final mesh, without Blender's start-up); rockgen's
# side is whole processes (start-up, generation, GPU order, physics, GLB encoding, writing the
# file), and rockgen's own in-process figure beside it. It proves what it measured: every
# Blender rock must report its triangles, every rockgen run must exit 0 and write the same bytes
# as the first run of its case, and rockgen's triangles come from its own report; otherwise it
# exits 1 without a table.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-11}
seeds=${2:-3}
rockgen=${ROCKGEN:-build/bin/rockgen}
[ -x "$rockgen" ] || { echo "blender: build first (scripts/build)" >&2; exit 1; }
command -v blender > /dev/null || { echo "blender: needs Debian's blender (apt-get install blender python3-numpy)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Blender: one process per detail level, one line per seed; the median of the per-triangle times.
blender_rocks() { # DETAIL -> "median_ns min_triangles max_triangles median_ms"
  blender -b --factory-startup --python bench/blender_rocks.py -- "$1" "$seeds" > "$work/blender.log" 2>&1 ||
    { echo "blender: Blender failed:" >&2; tail -20 "$work/blender.log" >&2; exit 1; }
  grep '^BLENDER ' "$work/blender.log" > "$work/rocks" || true
  [ "$(wc -l < "$work/rocks")" -eq "$seeds" ] ||
    { echo "blender: Blender made $(wc -l < "$work/rocks") of $seeds rocks:" >&2; tail -20 "$work/blender.log" >&2; exit 1; }
  sed 's/.*triangles=\([0-9]*\) seconds=\([0-9.]*\)/\1 \2/' "$work/rocks" > "$work/pairs"
  awk '$1 <= 0 { bad = 1 } END { exit bad }' "$work/pairs" || { echo "blender: a Blender rock has no triangles" >&2; exit 1; }
  local ns ms lo hi
  ns=$(awk '{ printf "%.0f\n", $2 * 1e9 / $1 }' "$work/pairs" | sort -g | awk '{ t[NR] = $1 } END { print t[int((NR + 1) / 2)] }')
  ms=$(awk '{ printf "%.1f\n", $2 * 1000 }' "$work/pairs" | sort -g | awk '{ t[NR] = $1 } END { print t[int((NR + 1) / 2)] }')
  lo=$(sort -g "$work/pairs" | head -1 | cut -d' ' -f1)
  hi=$(sort -g "$work/pairs" | tail -1 | cut -d' ' -f1)
  echo "$ns $lo $hi $ms"
}

# rockgen: the median wall time of `runs` whole processes, each file hashed like the first, and
# the median of rockgen's own "in X ms".
rockgen_rock() { # ITERATIONS -> "triangles median_ms inprocess_ms"
  local first="" h s e times=() inner=() line
  for ((i = 0; i < runs; i++)); do
    rm -f "$work/out.glb"
    s=$EPOCHREALTIME
    line=$("$rockgen" --seed 5 --iterations "$1" -o "$work/out.glb" 2>&1) ||
      { echo "blender: rockgen failed: $line" >&2; exit 1; }
    e=$EPOCHREALTIME
    times+=("$(awk -v s="$s" -v e="$e" 'BEGIN { printf "%.3f", (e - s) * 1000 }')")
    inner+=("$(sed -n 's/.* in \([0-9.]*\) ms$/\1/p' <<< "$line")")
    h=$(sha256sum < "$work/out.glb")
    [ -z "$first" ] && first=$h
    [ "$h" = "$first" ] || { echo "blender: rockgen wrote different bytes in run $i" >&2; exit 1; }
  done
  local n
  n=$(sed -n 's/.*(\([0-9]*\) triangles.*/\1/p' <<< "$line")
  [ -n "$n" ] && [ "$n" -gt 0 ] || { echo "blender: rockgen did not report its triangles" >&2; exit 1; }
  median() { printf '%s\n' "$@" | sort -g | awk '{ t[NR] = $1 } END { printf "%.1f", t[int((NR + 1) / 2)] }'; }
  echo "$n $(median "${times[@]}") $(median "${inner[@]}")"
}

echo "| generator | triangles | time (median) | per triangle | Blender ÷ rockgen, per triangle |"
echo "| --- | --- | --- | --- | --- |"
for pair in "3 6" "4 7"; do
  read -r detail iterations <<< "$pair"
  read -r b_ns b_lo b_hi b_ms <<< "$(blender_rocks "$detail")"
  read -r n whole inner <<< "$(rockgen_rock "$iterations")"
  whole_ns=$(awk -v t="$whole" -v n="$n" 'BEGIN { printf "%.0f", t * 1e6 / n }')
  inner_ns=$(awk -v t="$inner" -v n="$n" 'BEGIN { printf "%.0f", t * 1e6 / n }')
  echo "| Blender Rock Generator, detail $detail (in Blender, $seeds seeds) | $b_lo–$b_hi | $b_ms ms | $b_ns ns | 1 |"
  echo "| rockgen --iterations $iterations, whole process | $n | $whole ms | $whole_ns ns |" \
    "$(awk -v a="$b_ns" -v b="$whole_ns" 'BEGIN { printf "%.0f×", a / b }') |"
  echo "| rockgen --iterations $iterations, in-process (its own report) | $n | $inner ms | $inner_ns ns |" \
    "$(awk -v a="$b_ns" -v b="$inner_ns" 'BEGIN { printf "%.0f×", a / b }') |"
done
echo
echo "($(blender --version 2> /dev/null | head -1); rockgen $runs runs per row; $(date -u +%F), $(nproc) cores;" \
  "every rockgen GLB hashed like the first of its row.)"
