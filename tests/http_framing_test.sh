#!/usr/bin/env bash
# HTTP/1.1 framing over raw sockets against the rockd binary (tests/tools/framing.mjs): every case
# of issue 21 and the rest of RFC 9112's framing rules gets exactly the expected answers, in
# order, and the connection is closed exactly when it must be. Then the slow reader: an answer
# of megabytes read at 800 KB/s arrives whole although the write timeout is 1 s, and the access
# log records the bytes sent.
# Usage: http_framing_test.sh path/to/rockd
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
rockd=$1
dir=$(mktemp -d)
pid=
cleanup() { [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; tail -20 "$dir/log" 2>/dev/null; exit 1; }

"$rockd" --host 127.0.0.1 --port 0 --no-renderer --write-timeout 1 --threads 2 > "$dir/log" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q "listening on" "$dir/log" && break; sleep 0.05; done
port=$(grep -o 'listening on http://127.0.0.1:[0-9]*' "$dir/log" | grep -o '[0-9]*$') || fail "no start-up line"

node "$root/tests/tools/framing.mjs" 127.0.0.1 "$port" --check > "$dir/framing" || {
  grep -v '"problems":\[\]' "$dir/framing"
  fail "framing"
}
tail -1 "$dir/framing"

out=$(node "$root/tests/tools/slow_reader.mjs" 127.0.0.1 "$port" "/rock?seed=4&iterations=6&format=obj" 800) || fail "slow reader: $out"
echo "slow reader: $out"
sleep 1.2  # spdlog flushes every second
bytes=$(node -e 'console.log(JSON.parse(process.argv[1]).body)' "$out")
grep -q "GET /rock?seed=4&iterations=6&format=obj 200 ${bytes}B " "$dir/log" || fail "the access log does not record ${bytes}B"
# A reader that stops after 1 MB is logged with what it got, not with the whole body.
node "$root/tests/tools/slow_reader.mjs" 127.0.0.1 "$port" "/rock?seed=4&iterations=6&format=obj" 4000 1000000 > /dev/null
sleep 2.5  # the server notices at its next write, then spdlog flushes
line=$(grep "GET /rock?seed=4&iterations=6&format=obj 200 " "$dir/log" | tail -1)
grep -q "(cut short)" <<< "$line" || fail "a reader that went away is logged as served whole: $line"
sent=$(sed -E 's/.* 200 ([0-9]+)B .*/\1/' <<< "$line")
[ "$sent" -lt "$bytes" ] || fail "logged $sent bytes of $bytes for a reader that left early"
echo "http framing: OK"
