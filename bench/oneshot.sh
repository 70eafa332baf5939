#!/usr/bin/env bash
# bench/oneshot.sh [RUNS] — what an asset pipeline that shells out to rockgen pays per rock: the
# wall time of a whole process (start-up, generation, GPU order, physics, GLB encoding, writing
# the file), beside /bin/true, the cost of starting any process on this machine, measured in the
# same run with the same clock.
#
#   bench/oneshot.sh 21                        # after scripts/build; prints a Markdown table
#   ROCKGEN=/tmp/old/build/bin/rockgen bench/oneshot.sh 21   # another build, for before/after
#
# It proves what it measured: every run must exit 0 and write the same bytes as the first run of
# its case (SHA-256 of the file, checked after each run), and the triangle counts come from
# rockgen's own report; otherwise it exits 1 without a table.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-21}
rockgen=${ROCKGEN:-build/bin/rockgen}  # ROCKGEN=… times another build (a before/after pair)
[ -x "$rockgen" ] || { echo "oneshot: build first (scripts/build)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# median and min, in ms, of the wall times of `runs` runs of a command; with OUT set, each run's
# output file must hash like the first.
measure() {
  local out=$1 first="" times=() s e h
  shift
  for ((i = 0; i < runs; i++)); do
    rm -f "$work/out.glb"
    s=$EPOCHREALTIME
    "$@" > /dev/null 2> "$work/stderr" || { echo "oneshot: '$*' failed: $(cat "$work/stderr")" >&2; exit 1; }
    e=$EPOCHREALTIME
    times+=("$(awk -v s="$s" -v e="$e" 'BEGIN { printf "%.3f", (e - s) * 1000 }')")
    if [ -n "$out" ]; then
      h=$(sha256sum < "$work/out.glb")
      [ -z "$first" ] && first=$h
      [ "$h" = "$first" ] || { echo "oneshot: '$*' wrote different bytes in run $i" >&2; exit 1; }
    fi
  done
  printf '%s\n' "${times[@]}" | sort -n | awk '{ t[NR] = $1 } END { printf "%.1f %.1f\n", t[int((NR + 1) / 2)], t[1] }'
}

triangles() { # rockgen's own count from "wrote … (N triangles, …)"
  "$rockgen" --seed 5 --iterations "$1" -o "$work/out.glb" 2>&1 | sed -n 's/.*(\([0-9]*\) triangles.*/\1/p'
}

read -r true_med true_min <<< "$(measure "" /bin/true)"
read -r help_med help_min <<< "$(measure "" "$rockgen" --help)"
echo "| command | triangles | median | best | per triangle (median) | ÷ /bin/true (median) |"
echo "| --- | --- | --- | --- | --- | --- |"
echo "| \`/bin/true\` | — | $true_med ms | $true_min ms | — | 1 |"
echo "| \`rockgen --help\` | — | $help_med ms | $help_min ms | — | $(awk -v a="$help_med" -v b="$true_med" 'BEGIN { printf "%.1f", a / b }') |"
for it in 3 5 7; do
  n=$(triangles "$it")
  [ -n "$n" ] && [ "$n" -gt 0 ] || { echo "oneshot: rockgen did not report its triangles" >&2; exit 1; }
  read -r med best <<< "$(measure out "$rockgen" --seed 5 --iterations "$it" -o "$work/out.glb")"
  [ -s "$work/out.glb" ] || { echo "oneshot: no GLB written" >&2; exit 1; }
  echo "| \`rockgen --seed 5 --iterations $it -o x.glb\` | $n | $med ms | $best ms |" \
    "$(awk -v t="$med" -v n="$n" 'BEGIN { printf "%.0f ns", t * 1e6 / n }') |" \
    "$(awk -v a="$med" -v b="$true_med" 'BEGIN { printf "%.1f", a / b }') |"
done
echo
echo "($runs runs each, $(date -u +%F), $(nproc) cores; the GLB of every run hashed like the first.)"
