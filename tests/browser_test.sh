#!/usr/bin/env bash
# Starts the rockd binary on a free port and runs a browser test against it: the gallery's
# (tests/browser/gallery_test.mjs) unless another script of tests/browser is named.
# Usage: browser_test.sh path/to/rockd OUTPUT [script.mjs]
set -euo pipefail
rockd=$1 screenshot=$2 script=${3:-gallery_test.mjs}
here=$(cd "$(dirname "$0")" && pwd)
log=$(mktemp)
"$rockd" --port 0 --log-level warn --log-format text > "$log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -f "$log"' EXIT
# --log-level warn hides the start-up line; find the port from the process instead.
port=
for _ in $(seq 600); do
  port=$(ss -ltnpH 2>/dev/null | grep "pid=$pid," | grep -o '127.0.0.1:[0-9]*' | head -1 | cut -d: -f2) && [ -n "$port" ] && break
  sleep 0.05
done
[ -n "$port" ] || { echo "rockd did not start"; cat "$log"; exit 1; }
node "$here/browser/$script" "http://127.0.0.1:$port" "$screenshot"
