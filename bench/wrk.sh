# Shared by bench/http.sh and bench/cluster.sh: one wrk run, refused unless it measured what it
# names. Needs $dir (scratch), $secs, $body (the expected body size, or 0 to skip that check) and
# a fail function; connections=N before a call overrides the default 64.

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
  [ "${body:-0}" = 0 ] || awk -v p="$per" -v b="$body" 'BEGIN {exit !(p >= 0.99 * b && p <= 1.01 * b + 1024)}' ||
    fail "$name: $per bytes read per response, but the body is $body bytes: not the rock"
  echo "$line"
}

# Distinct seeds per request (every one a cache miss), from an offset per wrk thread.
write_miss_script() {
  cat > "$1" <<'LUA'
local threads, counter = {}, 1
function setup(thread) thread:set("base", counter * 100000000 + (tonumber(os.getenv("SEED_BASE")) or 0)); counter = counter + 1 end
function init() n = 0 end
function request() n = n + 1; return wrk.format("GET", "/rock?iterations=4&seed=" .. (base + n)) end
LUA
}

# nginx serving DIR/www as static files on PORT, in the foreground: the yardstick for rockd.
static_nginx_conf() {
  cat <<NGINX
daemon off;
worker_processes auto;
pid $1/static-nginx.pid;
error_log $1/static-nginx-error.log;
events { worker_connections 8192; }
http {
  access_log off;
  sendfile on;
  tcp_nodelay on;
  keepalive_requests 100000;
  types { model/gltf-binary glb; }
  server {
    listen 127.0.0.1:$2;
    root $1/www;
    add_header Cache-Control "public, max-age=31536000, immutable";
  }
}
NGINX
}
