#!/usr/bin/env bash
# Three rockd replicas behind nginx (scripts/cluster, deploy/nginx.conf.template) on loopback:
# same bytes and ETag from every replica, nginx HITs on repeats, one generation per distinct rock
# over all replicas, no failed request when a replica dies under load, and a restarted replica
# rejoins. Then `down` leaves nothing running.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
rockd=$1
export ROCKD_BIN=$rockd ROCKD_CLUSTER_DIR=$(mktemp -d)/cluster ROCKD_CLUSTER_ARGS="--no-renderer --max-triangles 100000" \
  ROCKD_CLUSTER_MEMORY_MB=128
cluster="$root/scripts/cluster"
load="node $root/tests/tools/load.mjs"
fail() { echo "FAIL: $*"; "$cluster" down || true; exit 1; }
trap '"$cluster" down >/dev/null 2>&1 || true' EXIT

mapfile -t urls < <("$cluster" up 3)
[ "${#urls[@]}" -eq 4 ] || fail "up 3 printed ${#urls[@]} lines, not 4"
edge=${urls[0]}
replicas=("${urls[@]:1}")
echo "edge $edge, replicas ${replicas[*]}"

generations() {  # summed over the replicas that answer
  local sum=0 r v
  for r in "${replicas[@]}"; do
    v=$(curl -fsS "$r/metrics" 2>/dev/null | awk '$1 == "rockd_generations_total" { print $2 }') || v=0
    sum=$((sum + ${v:-0}))
  done
  echo "$sum"
}

# 1. Every replica: the same bytes and the same ETag.
q="/rock?seed=77&iterations=4&format=glb"
for r in "${replicas[@]}"; do
  curl -fsS -D - -o "$ROCKD_CLUSTER_DIR/body" "$r$q" | tr -d '\r' | grep -i '^etag:' >> "$ROCKD_CLUSTER_DIR/etags"
  sha256sum < "$ROCKD_CLUSTER_DIR/body" >> "$ROCKD_CLUSTER_DIR/sums"
done
[ "$(sort -u "$ROCKD_CLUSTER_DIR/etags" | wc -l)" -eq 1 ] || fail "ETags differ: $(cat "$ROCKD_CLUSTER_DIR/etags")"
[ "$(sort -u "$ROCKD_CLUSTER_DIR/sums" | wc -l)" -eq 1 ] || fail "bodies differ between replicas"

# 2. Through nginx: a miss, then a HIT with the same bytes.
status() { curl -fsS -D - -o "$ROCKD_CLUSTER_DIR/edge" "$edge$1" | tr -d '\r' | awk -F': ' 'tolower($1) == "x-cache-status" { print $2 }'; }
[ "$(status "$q")" = MISS ] || fail "first request through nginx is not a MISS"
[ "$(status "$q")" = HIT ] || fail "repeated request is not an nginx HIT"
cmp -s "$ROCKD_CLUSTER_DIR/edge" "$ROCKD_CLUSTER_DIR/body" || fail "nginx's HIT differs from the replicas' bytes"
# ... and the HIT says so in X-Cache too, not the replica's MISS of the first answer.
xcache=$(curl -fsS -D - -o /dev/null "$edge$q" | tr -d '\r' | awk -F': ' 'tolower($1) == "x-cache" { print $2 }')
[ "$xcache" = HIT ] || fail "an nginx HIT carries X-Cache: $xcache"

# 2b. Request smuggling cannot poison the edge: carriers whose bodies are requests, then victims
# (issue 21's targeted attack); every victim's cached body is the replicas' own.
out=$(node "$root/tests/tools/poison.mjs" "$edge" "${replicas[0]}" 16) || fail "poisoned: $out"
echo "smuggling: $out"

# 3. N distinct rocks, each asked four times at once: exactly N generations over all replicas.
before=$(generations)
out=$($load "$edge" "/rock?iterations=3&seed=5{i}00" 24 4)
$load "$edge" "/rock?iterations=3&seed=5{i}00" 24 8 > /dev/null
echo "distinct: $out"
grep -q '"statuses":{"200":24}' <<< "$out" || fail "distinct rocks: $out"
after=$(generations)
[ $((after - before)) -eq 24 ] || fail "24 distinct rocks made $((after - before)) generations"
# ... spread over the replicas, not all on one.
busy=0
for r in "${replicas[@]}"; do
  v=$(curl -fsS "$r/metrics" | awk '$1 == "rockd_generations_total" { print $2 }')
  [ "${v:-0}" -gt 1 ] && busy=$((busy + 1))
done
[ "$busy" -ge 2 ] || fail "the keys did not spread over the replicas"

# 4. A replica killed under load (cold keys, so every request goes upstream): every answer 200.
victim_pid=$(awk 'NR == 2 { print $1 }' "$ROCKD_CLUSTER_DIR/replicas")
victim_url=${replicas[1]}
out=$(KILL_PID=$victim_pid KILL_AFTER=40 $load "$edge" "/rock?iterations=4&seed=9{i}1" 200 4)
echo "fail-over: $out"
grep -q '"statuses":{"200":200}' <<< "$out" || fail "requests failed while a replica died: $out"
alive() { [ -e "/proc/$1" ] && ! grep -q '^[0-9]* ([^)]*) Z' "/proc/$1/stat" 2>/dev/null; }  # a zombie is dead
for _ in $(seq 40); do alive "$victim_pid" || break; sleep 0.05; done
alive "$victim_pid" && fail "the replica was not killed"

# 5. The replica restarted on its port rejoins: after fail_timeout, its keys come back to it.
port=${victim_url##*:}
# shellcheck disable=SC2086
"$rockd" --host 127.0.0.1 --port "$port" $ROCKD_CLUSTER_ARGS --memory-mb 128 > "$ROCKD_CLUSTER_DIR/restarted.log" 2>&1 &
restarted=$!
sed -i "2s/^[0-9]*/$restarted/" "$ROCKD_CLUSTER_DIR/replicas"  # so that down stops it
for _ in $(seq 100); do curl -fsS "$victim_url/healthz" >/dev/null 2>&1 && break; sleep 0.05; done
sleep 2.5  # nginx's fail_timeout
out=$($load "$edge" "/rock?iterations=3&seed=7{i}3" 60 4)
grep -q '"statuses":{"200":60}' <<< "$out" || fail "after the restart: $out"
v=$(curl -fsS "$victim_url/metrics" | awk '$1 == "rockd_generations_total" { print $2 }')
[ "${v:-0}" -gt 0 ] || fail "the restarted replica got none of its keys back"
echo "restarted replica generated $v of 60"

# 6. down stops exactly what up started.
pids=$(awk '{ print $1 }' "$ROCKD_CLUSTER_DIR/replicas"; cat "$ROCKD_CLUSTER_DIR/nginx.pid")
"$cluster" down
for p in $pids; do alive "$p" && fail "process $p still runs after down"; done
[ ! -e "$ROCKD_CLUSTER_DIR" ] || fail "down left $ROCKD_CLUSTER_DIR"
echo "cluster: OK"
