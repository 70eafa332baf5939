#!/usr/bin/env bash
# bench/ab.sh BEFORE_BIN_DIR FILTER COUNTER [ROUNDS] — one rock_bench counter from two builds,
# run alternately ROUNDS times (default 6), so that both see the same minutes of a shared VM.
# Prints the best, median and worst of each side; the figures in bench/RESULTS.md's "before → after"
# lines come from it, e.g.
#
#   git worktree add /tmp/old HEAD~1 && cmake -S /tmp/old -B /tmp/old/build -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#     && cmake --build /tmp/old/build --target rock_bench
#   bench/ab.sh /tmp/old/build/bin BM_HullAndPhysics hull64_best_ms 8
#
# It exits 1 when either build does not report the counter.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 3 ] || { sed -n '2,12p' "$0" >&2; exit 1; }
before=$1 filter=$2 counter=$3 rounds=${4:-6}
after=build/bin
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for ((i = 0; i < rounds; i++)); do
  for side in before after; do
    dir=${!side}
    value=$("$dir/rock_bench" --benchmark_filter="$filter" 2>&1 | grep -o "$counter=[0-9.e+-]*" | head -1 | cut -d= -f2)
    [ -n "$value" ] || { echo "ab: $dir/rock_bench reports no $counter for $filter" >&2; exit 1; }
    echo "$value" >> "$work/$side"
  done
done
for side in before after; do
  sort -g "$work/$side" | awk -v side="$side" -v dir="${!side}" \
    '{ v[NR] = $1 } END { printf "%-6s %-28s best %s  median %s  worst %s\n", side, dir, v[1], v[int((NR + 1) / 2)], v[NR] }'
done
