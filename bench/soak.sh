#!/usr/bin/env bash
# Soak: rockd under a mix of hits, misses, OBJ and previews, 304s, bad queries and 100 slow or
# idle clients for a fixed time; reports errors, p50/p99 per kind and resident memory each second
# against the budget. Needs scripts/build first.
#   bench/soak.sh [SECONDS] [MEMORY_MB]      (default 60 s, 256 MiB)
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60} budget=${2:-256}
dir=$(mktemp -d)
trap 'kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -rf "$dir"' EXIT
build/bin/rockd --port 0 --memory-mb "$budget" --max-triangles 100000 --read-timeout 5 > "$dir/log" 2>&1 &
pid=$!
for _ in $(seq 200); do grep -q "listening on" "$dir/log" && break; sleep 0.05; done
port=$(grep -o 'listening on http://127.0.0.1:[0-9]*' "$dir/log" | grep -o '[0-9]*$')
grep -o 'memory budget.*' "$dir/log"
node bench/soak.mjs "http://127.0.0.1:$port" "$pid" "$secs"
echo "budget $budget MiB; resident must stay under $((budget + 64)) MiB"
