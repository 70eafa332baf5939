#!/usr/bin/env bash
# The production topology, measured: rockd replicas behind nginx (scripts/cluster), with wrk.
#   bench/cluster.sh [seconds-per-run]      (default 10; needs scripts/build first)
# (a) cached hits through nginx (X-Cache-Status HIT) beside nginx serving the same bytes as a
#     static file: requests/s and their ratio; (b) cold misses (distinct seeds, iterations 4)
#     through nginx with 1, 2 and 3 replicas; (c) fail-over: a replica killed under cold load,
#     every answer still 200, and the slowest request after the kill.
# Like bench/http.sh, it refuses to print a table it did not measure: same bytes from every
# side before the runs, every response 2xx and of the body's size.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-10}
dir=$(mktemp -d)
chmod 755 "$dir"
export ROCKD_CLUSTER_DIR=$dir/cluster ROCKD_CLUSTER_ARGS="--no-renderer --log-level info" ROCKD_CLUSTER_MEMORY_MB=256
static_pid=""
cleanup() { scripts/cluster down >/dev/null 2>&1 || true; [ -n "$static_pid" ] && kill "$static_pid" 2>/dev/null; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "bench/cluster.sh: $*" >&2; exit 1; }
. bench/wrk.sh

query="seed=42&iterations=4"
build/bin/rockgen -q --seed 42 --iterations 4 -o "$dir/rock.glb"
mkdir -p "$dir/www" && cp "$dir/rock.glb" "$dir/www/rock.glb" && chmod -R a+rX "$dir/www"
body=$(stat -c %s "$dir/rock.glb")
write_miss_script "$dir/miss.lua"

# The yardstick: nginx serving the rock as a file, with the same worker settings as the edge.
static_port=$((20000 + RANDOM % 12000))  # below the ephemeral range (32768 …): see scripts/cluster
static_nginx_conf "$dir" "$static_port" > "$dir/static.conf"
nginx -c "$dir/static.conf" -p "$dir" & static_pid=$!

cold=()
for n in 1 2 3; do
  mapfile -t urls < <(scripts/cluster up "$n")
  edge=${urls[0]}
  read -r c_rps c_p50 c_p99 _ _ < <(SEED_BASE=$((n * 10000000)) run "cold-$n" -s "$dir/miss.lua" "$edge/") || exit 1
  cold+=("$c_rps $c_p50 $c_p99")
  if [ "$n" = 3 ]; then
    # Hits: warm the key, check the bytes on both sides, then measure.
    curl -fsS -o /dev/null "$edge/rock?$query"
    [ "$(curl -fsS -o "$dir/edge.glb" -D - "$edge/rock?$query" | tr -d '\r' | awk -F': ' 'tolower($1)=="x-cache-status" {print $2}')" = HIT ] ||
      fail "the edge does not answer the warm key from its cache"
    cmp -s "$dir/edge.glb" "$dir/rock.glb" || fail "the edge's bytes differ from rockgen's"
    curl -fsS -o "$dir/static.glb" "http://127.0.0.1:$static_port/rock.glb"
    cmp -s "$dir/static.glb" "$dir/rock.glb" || fail "the static nginx's bytes differ from rockgen's"
    # A first wrk run against a fresh nginx has a p99 of ~400 ms (its workers warming up, seen
    # on the first run only): one second of warm-up for both sides, not measured.
    wrk -t2 -c64 -d1s "$edge/rock?$query" > /dev/null
    wrk -t2 -c64 -d1s "http://127.0.0.1:$static_port/rock.glb" > /dev/null
    read -r h_rps h_p50 h_p99 _ _ < <(run edge-hits "$edge/rock?$query") || exit 1
    read -r s_rps s_p50 s_p99 _ _ < <(run static "http://127.0.0.1:$static_port/rock.glb") || exit 1
    # Fail-over: kill the second replica after 100 of 400 cold answers.
    victim=$(awk 'NR == 2 { print $1 }' "$ROCKD_CLUSTER_DIR/replicas")
    failover=$(KILL_PID=$victim KILL_AFTER=100 node tests/tools/load.mjs "$edge" "/rock?iterations=4&seed=8{i}8" 400 8)
    grep -q '"statuses":{"200":400}' <<< "$failover" || fail "requests failed during fail-over: $failover"
  fi
  scripts/cluster down
done

echo "wrk -t2 -c64 -d${secs}s on $(nproc) cores, rockd replicas and nginx on the same machine; GLB of $query: $body bytes"
printf "%-44s %12s %10s %10s\n" "" "requests/s" "p50 ms" "p99 ms"
printf "%-44s %12s %10s %10s\n" "edge (nginx proxy_cache HIT), 3 replicas" "$h_rps" "$h_p50" "$h_p99"
printf "%-44s %12s %10s %10s\n" "nginx, same bytes as a static file" "$s_rps" "$s_p50" "$s_p99"
for n in 1 2 3; do
  read -r c_rps c_p50 c_p99 <<< "${cold[$((n - 1))]}"
  printf "%-44s %12s %10s %10s\n" "cold misses through the edge, $n replica(s)" "$c_rps" "$c_p50" "$c_p99"
done
awk -v a="$h_rps" -v b="$s_rps" 'BEGIN {printf "edge HIT / static nginx: %.2f\n", a / b}'
read -r one _ <<< "${cold[0]}"; read -r three _ <<< "${cold[2]}"
awk -v a="$three" -v b="$one" 'BEGIN {printf "cold, 3 replicas / 1: %.2f (all on these cores: more replicas add no CPU)\n", a / b}'
echo "fail-over (a replica SIGKILLed after 100 of 400 cold requests, 8 at a time): $failover"
