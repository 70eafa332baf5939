#!/usr/bin/env bash
# HTTP/1.1 framing, rockd beside nginx serving the same bytes as static files: the cases of
# tests/tools/framing.mjs sent over raw sockets to both, one table row per case with the statuses
# that came back and the connection's state after them (open, closed, reset). Markdown on stdout;
# the table in docs/operations.md ("A strict HTTP/1.1 edge") is this output.
#   bench/framing.sh          (needs scripts/build first)
#   ROCKD=… bench/framing.sh  another build of rockd
# It proves it compared the same bytes, or exits non-zero: both servers answer /healthz,
# /metrics and /openapi.yaml with 200 and the same body for /openapi.yaml before the cases run.
set -euo pipefail
cd "$(dirname "$0")/.."
rockd_port=18191 nginx_port=18192
dir=$(mktemp -d)
chmod 755 "$dir"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "bench/framing.sh: $*" >&2; exit 1; }
. bench/wrk.sh

"${ROCKD:-build/bin/rockd}" --port $rockd_port --no-renderer --log-level warn > "$dir/rockd.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$rockd_port/healthz" -o /dev/null && break; sleep 0.05; done
mkdir -p "$dir/www"
for f in healthz metrics openapi.yaml; do curl -sf "http://127.0.0.1:$rockd_port/$f" -o "$dir/www/$f" || fail "rockd /$f"; done
chmod -R a+rX "$dir/www"
static_nginx_conf "$dir" "$nginx_port" > "$dir/nginx.conf"
nginx -c "$dir/nginx.conf" -p "$dir" &
pids+=($!)
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$nginx_port/healthz" -o /dev/null && break; sleep 0.05; done
for f in healthz metrics openapi.yaml; do
  [ "$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$nginx_port/$f")" = 200 ] || fail "nginx does not serve /$f"
done
cmp -s <(curl -s "http://127.0.0.1:$nginx_port/openapi.yaml") <(curl -s "http://127.0.0.1:$rockd_port/openapi.yaml") ||
  fail "nginx and rockd serve different bytes"

node tests/tools/framing.mjs 127.0.0.1 $rockd_port --markdown > "$dir/rockd.md"
node tests/tools/framing.mjs 127.0.0.1 $nginx_port --markdown > "$dir/nginx.md"
[ "$(wc -l < "$dir/rockd.md")" = "$(wc -l < "$dir/nginx.md")" ] || fail "the two runs have different cases"
echo "| case | rockd | nginx $(nginx -v 2>&1 | grep -o '[0-9.]*$') (static files) |"
echo "| --- | --- | --- |"
paste -d'\t' <(tail -n +3 "$dir/rockd.md") <(tail -n +3 "$dir/nginx.md") |
  awk -F'\t' '{ split($1, r, " \\| "); split($2, n, " \\| "); sub(/ \|$/, "", r[3]); sub(/ \|$/, "", n[3]);
               printf "%s | %s, %s | %s, %s |\n", r[1], r[2], r[3], n[2], n[3] }'
