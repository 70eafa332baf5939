#!/usr/bin/env bash
# The rockd binary as an operator runs it: flags from the environment, bodies byte-for-byte equal
# to rockgen's, and SIGTERM draining the request in flight before exiting 0.
# Usage: rockd_e2e_test.sh path/to/rockd path/to/rockgen
set -euo pipefail
rockd=$1 rockgen=$2
dir=$(mktemp -d)
pid=
cleanup() { [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; cat "$dir/log" 2>/dev/null | tail -20; exit 1; }

help=$("$rockd" --help)
grep -q -- "--max-triangles" <<< "$help" || fail "--help lacks --max-triangles"

# Port 0 picks a free port; the start-up line says which. Flags come from ROCKD_* as well.
ROCKD_PORT=0 ROCKD_CACHE_MB=16 ROCKD_MEMORY_MB=2048 ROCKD_LOG_FORMAT=json "$rockd" --host 127.0.0.1 --max-triangles 2000000 > "$dir/log" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q "listening on" "$dir/log" && break; sleep 0.05; done
port=$(grep -o 'listening on http://127.0.0.1:[0-9]*' "$dir/log" | grep -o '[0-9]*$') || fail "no start-up line"
grep -q 'bodies 16, ' "$dir/log" || fail "ROCKD_CACHE_MB not applied"
base="http://127.0.0.1:$port"

for fmt in glb gltf obj; do
  curl -sf "$base/rock?seed=11&base=octa&iterations=4&format=$fmt" -o "$dir/http.$fmt" || fail "GET $fmt"
  "$rockgen" -q --seed 11 --base octa --iterations 4 -o "$dir/cli.$fmt"
  cmp "$dir/http.$fmt" "$dir/cli.$fmt" || fail "$fmt body differs from rockgen's"
done
# The renderer's bytes too: a textured GLB and a preview, from rockd's render pool and from
# rockgen's own renderer (they once drew with different granite textures).
curl -sf "$base/rock?seed=11&iterations=3&textures=256" -o "$dir/http-textured.glb" || fail "GET textured"
"$rockgen" -q --seed 11 --iterations 3 --textures 256 -o "$dir/cli-textured.glb"
cmp "$dir/http-textured.glb" "$dir/cli-textured.glb" || fail "the textured GLB differs from rockgen's"
curl -sf "$base/rock/preview.png?seed=11&iterations=3&width=128&height=96" -o "$dir/http.png" || fail "GET preview"
"$rockgen" -q --seed 11 --iterations 3 --width 128 --height 96 --preview "$dir/cli.png"
cmp "$dir/http.png" "$dir/cli.png" || fail "the preview differs from rockgen's"
# The access log is one JSON object per line.
grep '"msg":"request"' "$dir/log" | head -1 | node -e 'JSON.parse(require("fs").readFileSync(0,"utf8"))' || fail "access log is not JSON"

# SIGTERM while a slow rock is being made and a slow reader is still taking an answer the gate
# writes: both are delivered whole, then rockd exits 0.
curl -sf "$base/rock?seed=4&iterations=6&format=obj" -o /dev/null
node "$(dirname "$0")/tools/slow_reader.mjs" 127.0.0.1 "$port" "/rock?seed=4&iterations=6&format=obj" 2000 > "$dir/reader" &
reader_pid=$!
for _ in $(seq 200); do curl -sf "$base/healthz" | grep -q '"writing": [1-9]' && break; sleep 0.01; done
curl -sf "$base/healthz" | grep -q '"writing": [1-9]' || fail "the gate is not writing the slow reader's answer"
curl -sf "$base/rock?seed=12&iterations=8" -o "$dir/slow.glb" &
curl_pid=$!
for _ in $(seq 200); do
  metrics=$(curl -sf "$base/metrics" || true); grep -q '^rockd_inflight_generations 1' <<< "$metrics" && break
  sleep 0.01
done
kill -TERM "$pid"
wait "$curl_pid" || fail "the request in flight was dropped"
wait "$reader_pid" || fail "the slow reader's answer was cut when rockd drained: $(cat "$dir/reader")"
"$rockgen" -q --seed 12 --iterations 8 -o "$dir/slow-cli.glb"
cmp "$dir/slow.glb" "$dir/slow-cli.glb" || fail "drained body differs"
set +e; wait "$pid"; rc=$?; set -e
pid=
[ "$rc" -eq 0 ] || fail "rockd exited $rc after SIGTERM"
grep -q "SIGTERM" "$dir/log" || fail "no shutdown log line"
# --no-renderer (here from the environment): meshes as before, previews 503, /healthz says so.
ROCKD_NO_RENDERER=1 "$rockd" --port 0 > "$dir/log2" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q "listening on" "$dir/log2" && break; sleep 0.05; done
port=$(grep -o 'listening on http://127.0.0.1:[0-9]*' "$dir/log2" | grep -o '[0-9]*$') || fail "no start-up line"
code=$(curl -s -o "$dir/p.json" -w '%{http_code}' "http://127.0.0.1:$port/rock/preview.png?seed=1")
[ "$code" = 503 ] || fail "preview with --no-renderer answered $code"
health=$(curl -sf "http://127.0.0.1:$port/healthz"); grep -q '"disabled"' <<< "$health" || fail "healthz does not say the renderer is disabled"
curl -sf "http://127.0.0.1:$port/rock?seed=1" -o /dev/null || fail "meshes not served without the renderer"
kill -TERM "$pid"; wait "$pid"; pid=
echo "rockd end-to-end: all checks passed"
