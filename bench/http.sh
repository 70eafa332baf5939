#!/usr/bin/env bash
# HTTP benchmark of rockd against nginx serving the same bytes, with wrk, on loopback.
#   bench/http.sh [seconds-per-run]      (default 10; needs scripts/build first)
#   ROCKD=… ROCKGEN=… bench/http.sh 5    another build of both, for a before/after pair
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

. bench/wrk.sh

query="seed=42&iterations=4"
"${ROCKGEN:-build/bin/rockgen}" -q --seed 42 --iterations 4 -o "$dir/rock.glb"
mkdir -p "$dir/www" && cp "$dir/rock.glb" "$dir/www/rock.glb"

"${ROCKD:-build/bin/rockd}" --port $rockd_port --log-level warn > "$dir/rockd.log" 2>&1 &
pids+=($!)
static_nginx_conf "$dir" "$nginx_port" > "$dir/nginx.conf"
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

read -r r_rps r_p50 r_p99 r_per _ < <(run rockd-hits "http://127.0.0.1:$rockd_port/rock?$query") || exit 1
read -r n_rps n_p50 n_p99 n_per _ < <(run nginx "http://127.0.0.1:$nginx_port/rock.glb") || exit 1

write_miss_script "$dir/miss.lua"
read -r m_rps m_p50 m_p99 _ _ < <(run misses -s "$dir/miss.lua" "http://127.0.0.1:$rockd_port/") || exit 1
read -r q_rps q_p50 q_p99 _ _ < <(connections=2 run misses-2 -s "$dir/miss.lua" "http://127.0.0.1:$rockd_port/") || exit 1

echo "wrk -t2 -c64 -d${secs}s on $(nproc) cores; GLB of $query: $body bytes; bytes read per response: rockd $r_per, nginx $n_per"
printf "%-28s %12s %10s %10s\n" "" "requests/s" "p50 ms" "p99 ms"
printf "%-28s %12s %10s %10s\n" "rockd, cached hits" "$r_rps" "$r_p50" "$r_p99"
printf "%-28s %12s %10s %10s\n" "nginx, same bytes (static)" "$n_rps" "$n_p50" "$n_p99"
printf "%-28s %12s %10s %10s\n" "rockd, cold misses (it=4)" "$m_rps" "$m_p50" "$m_p99"
printf "%-28s %12s %10s %10s\n" "  … at 2 connections" "$q_rps" "$q_p50" "$q_p99"
awk -v a="$r_rps" -v b="$n_rps" 'BEGIN {printf "rockd / nginx hit throughput: %.2f\n", a / b}'
