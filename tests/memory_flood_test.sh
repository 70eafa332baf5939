#!/usr/bin/env bash
# rockd under a memory budget: a flood of distinct rocks, OBJ and glTF bodies, previews and
# /rock.json, eight at a time, stays within --memory-mb + 64 MiB of resident memory.
set -euo pipefail
rockd=$1
dir=$(mktemp -d)
pid=""
trap 'kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; cat "$dir/log"; exit 1; }
# A budget that cannot hold the largest rock the server allows is refused at start, naming the flags.
rc=0
"$rockd" --port 0 --memory-mb 64 --no-renderer > "$dir/small.log" 2>&1 || rc=$?
[ "$rc" = 2 ] || { cat "$dir/small.log"; echo "FAIL: --memory-mb 64 with --max-triangles 400000 started (rc $rc)"; exit 1; }
grep -q -- "--memory-mb 64" "$dir/small.log" && grep -q -- "--max-triangles" "$dir/small.log" ||
  { cat "$dir/small.log"; echo "FAIL: the refusal does not name --memory-mb and --max-triangles"; exit 1; }

# Starts rockd with the given flags; sets pid and port. --log-level warn hides the start-up line,
# so the port comes from the socket table.
start() {
  "$rockd" --port 0 --log-level warn "$@" > "$dir/log" 2>&1 &
  pid=$!
  port=""
  for _ in $(seq 400); do
    port=$(ss -Hltnp 2>/dev/null | grep "pid=$pid," | grep -o '127.0.0.1:[0-9]*' | head -1 | cut -d: -f2) || true
    [ -n "$port" ] && break
    sleep 0.05
  done
  [ -n "$port" ] || fail "rockd $* did not start"
}

budget=224
start --memory-mb "$budget" --max-triangles 100000
node "$(dirname "$0")/tools/memory_flood.mjs" "http://127.0.0.1:$port" "$pid" "$budget" 64 || fail "over budget or a bad answer"
kill "$pid"; wait "$pid" 2>/dev/null || true

# Issue 21's flood at the default budget: 64 connections asking only the most expensive distinct
# work (iterations-7 OBJ, 1024-px textures with and without levels of detail, 2048² previews,
# glTF), all with Accept-Encoding: gzip; then 3 s at rest. Peak within budget + 64 MiB.
start
MIX=heavy CONC=64 REST_MS=3000 node "$(dirname "$0")/tools/memory_flood.mjs" "http://127.0.0.1:$port" "$pid" 512 64 ||
  fail "the heavy flood went over budget or got a bad answer"
