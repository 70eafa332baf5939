#!/usr/bin/env bash
# HTTP benchmark of rockd against nginx serving the same bytes, with wrk, on loopback.
#   bench/http.sh [seconds-per-run]      (default 10; needs scripts/build first)
# (a) cached GLB hits at 64 connections, rockd vs nginx: requests/s and their ratio;
# (b) p50/p99 latency of both; (c) cold misses for distinct seeds at iterations 4, at 64
# connections (queueing on the cores) and at 2 (the latency of one miss).
# Not a test: figures depend on the machine, so only ratios from one run mean much.
# It proves that it measured what it names, or exits non-zero without a table: both servers
# answer 200 with the same bytes before the runs, every response of every run is 2xx (wrk's
# "Non-2xx" line), and the bytes read per response are the body's size plus headers.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-10}
rockd_port=18181 nginx_port=18182
dir=$(mktemp -d)
chmod 755 "$dir"  # nginx's workers (user nobody) must read what it serves: mktemp makes 0700
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$dir"; }
trap cleanup EXIT

query="seed=42&iterations=4"
build/bin/rockgen -q --seed 42 --iterations 4 -o "$dir/rock.glb"
mkdir -p "$dir/www" && cp "$dir/rock.glb" "$dir/www/rock.glb"

build/bin/rockd --port $rockd_port --log-level warn > "$dir/rockd.log" 2>&1 &
pids+=($!)
cat > "$dir/nginx.conf" <<NGINX
daemon off;
worker_processes auto;
pid $dir/nginx.pid;
error_log $dir/nginx-error.log;
events { worker_connections 1024; }
http {
  access_log off;
  sendfile on;
  tcp_nodelay on;
  keepalive_requests 100000;
  types { model/gltf-binary glb; }
  server {
    listen 127.0.0.1:$nginx_port;
    root $dir/www;
    add_header Cache-Control "public, max-age=31536000, immutable";
  }
}
NGINX
nginx -c "$dir/nginx.conf" -p "$dir" &
pids+=($!)
for _ in $(seq 100); do
  curl -sf "http://127.0.0.1:$rockd_port/healthz" >/dev/null && curl -sf "http://127.0.0.1:$nginx_port/rock.glb" -o /dev/null && break
  sleep 0.05
done
chmod -R a+rX "$dir/www"
fail() { echo "bench/http.sh: $*" >&2; exit 1; }
for url in "http://127.0.0.1:$rockd_port/rock?$query" "http://127.0.0.1:$nginx_port/rock.glb"; do
  code=$(curl -s -o "$dir/served.glb" -w '%{http_code}' "$url")
  [ "$code" = 200 ] || fail "$url answered $code, not 200"
  cmp -s "$dir/served.glb" "$dir/www/rock.glb" || fail "$url does not serve the bytes of rockgen's rock.glb"
done
body=$(stat -c %s "$dir/rock.glb")

# wrk's summary → "rps p50 p99 bytes-per-response non-2xx" (latencies in ms; wrk's units are 1024-based)
summary() {
  awk '/Requests\/sec/ {rps=$2}
       function ms(v) { if (v ~ /us$/) return v/1000; if (v ~ /ms$/) return v+0; if (v ~ /s$/) return v*1000; return v }
       function bytes(v) { if (v ~ /GB$/) return v*1073741824; if (v ~ /MB$/) return v*1048576; if (v ~ /KB$/) return v*1024; return v+0 }
       $1=="50%" {p50=ms($2)} $1=="99%" {p99=ms($2)}
       / requests in / {requests=$1; read=bytes($5)}
       /Non-2xx/ {bad=$NF}
       END {printf "%.0f %.3f %.3f %.0f %d\n", rps, p50, p99, (requests ? read / requests : 0), bad}'
}
# run NAME wrk-arguments…: one wrk run, refused unless every response was a 2xx of the body's size.
run() {
  local name=$1; shift
  wrk -t2 -c${connections:-64} -d"${secs}s" --latency "$@" > "$dir/$name.wrk" 2>&1 || fail "wrk failed: $(tail -3 "$dir/$name.wrk")"
  local line; line=$(summary < "$dir/$name.wrk")
  read -r _ _ _ per bad <<< "$line"
  [ "${bad:-0}" = 0 ] || fail "$name: $bad responses were not 2xx (see $dir/$name.wrk)"
  # 1 % for wrk's rounding of the total; headers add well under 1 KiB.
  awk -v p="$per" -v b="$body" 'BEGIN {exit !(p >= 0.99 * b && p <= 1.01 * b + 1024)}' ||
    fail "$name: $per bytes read per response, but the body is $body bytes: not the rock"
  echo "$line"
}

read -r r_rps r_p50 r_p99 r_per _ < <(run rockd-hits "http://127.0.0.1:$rockd_port/rock?$query") || exit 1
read -r n_rps n_p50 n_p99 n_per _ < <(run nginx "http://127.0.0.1:$nginx_port/rock.glb") || exit 1

cat > "$dir/miss.lua" <<'LUA'
local threads, counter = {}, 1
function setup(thread) thread:set("base", counter * 100000000); counter = counter + 1 end
function init() n = 0 end
function request() n = n + 1; return wrk.format("GET", "/rock?iterations=4&seed=" .. (base + n)) end
LUA
read -r m_rps m_p50 m_p99 _ _ < <(run misses -s "$dir/miss.lua" "http://127.0.0.1:$rockd_port/") || exit 1
read -r q_rps q_p50 q_p99 _ _ < <(connections=2 run misses-2 -s "$dir/miss.lua" "http://127.0.0.1:$rockd_port/") || exit 1

echo "wrk -t2 -c64 -d${secs}s on $(nproc) cores; GLB of $query: $body bytes; bytes read per response: rockd $r_per, nginx $n_per"
printf "%-28s %12s %10s %10s\n" "" "requests/s" "p50 ms" "p99 ms"
printf "%-28s %12s %10s %10s\n" "rockd, cached hits" "$r_rps" "$r_p50" "$r_p99"
printf "%-28s %12s %10s %10s\n" "nginx, same bytes (static)" "$n_rps" "$n_p50" "$n_p99"
printf "%-28s %12s %10s %10s\n" "rockd, cold misses (it=4)" "$m_rps" "$m_p50" "$m_p99"
printf "%-28s %12s %10s %10s\n" "  … at 2 connections" "$q_rps" "$q_p50" "$q_p99"
awk -v a="$r_rps" -v b="$n_rps" 'BEGIN {printf "rockd / nginx hit throughput: %.2f\n", a / b}'
