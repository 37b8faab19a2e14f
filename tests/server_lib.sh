# Sourced by the shell tests, after setting $bin (the build's bin/): a scratch
# directory $tmp removed at exit, fail(), and a pomcpe-server on a free
# loopback port that is killed at exit if a test fails.
#   start_server ARGS...   starts it; sets $server_pid and $address
#   stop_server            SIGTERM; the exit code must be 0
# Server output goes to $tmp/server.out and $tmp/server.err.
tmp=$(mktemp -d)
server_pid=
cleanup() {
  [ -n "$server_pid" ] && kill -9 "$server_pid" 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

start_server() {
  "$bin/pomcpe-server" --address=127.0.0.1:0 "$@" >"$tmp/server.out" 2>"$tmp/server.err" &
  server_pid=$!
  # Up to 20 s: a sanitizer build on a loaded machine starts slowly.
  for _ in $(seq 400); do [ -s "$tmp/server.out" ] && break; sleep 0.05; done
  address=$(head -n1 "$tmp/server.out" | sed -n 's/^listening on //p')
  [ -n "$address" ] || fail "server printed no address: $(cat "$tmp/server.out" "$tmp/server.err")"
}

stop_server() {
  kill -TERM "$server_pid"
  local rc=0
  wait "$server_pid" || rc=$?
  server_pid=
  [ $rc -eq 0 ] || fail "server exit code $rc after SIGTERM"
}
