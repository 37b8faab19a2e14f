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
  # A previous server's output must go first: the new one's redirection
  # truncates the file only once its process runs, and until then the wait
  # below would read the old address (a second server in one test then
  # failed now and then, "server printed no address").
  rm -f "$tmp/server.out" "$tmp/server.err"
  "$bin/pomcpe-server" --address=127.0.0.1:0 --state_dir="$tmp/state" "$@" >"$tmp/server.out" 2>"$tmp/server.err" &
  server_pid=$!
  address=
  # Up to 20 s by the clock (a sanitizer build on a loaded machine starts
  # slowly; counting sleeps is not a clock), until the first line is complete
  # (a line still being written would give half an address), or until the
  # server has exited.
  local deadline=$((SECONDS + 20))
  while [ "$SECONDS" -lt "$deadline" ]; do
    if [ -s "$tmp/server.out" ] && [ -z "$(tail -c1 "$tmp/server.out")" ]; then
      address=$(sed -n '1s/^listening on //p' "$tmp/server.out")
      break
    fi
    kill -0 "$server_pid" 2>/dev/null || break
    sleep 0.05
  done
  [ -n "$address" ] || fail "server printed no address (alive: $(kill -0 "$server_pid" 2>/dev/null \
    && echo yes || echo no), ${SECONDS}s): $(cat "$tmp/server.out" "$tmp/server.err")"
}

stop_server() {
  kill -TERM "$server_pid"
  local rc=0
  wait "$server_pid" || rc=$?
  server_pid=
  [ $rc -eq 0 ] || fail "server exit code $rc after SIGTERM"
}
