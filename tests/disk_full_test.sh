#!/usr/bin/env bash
# The disk fills: a pomcpe-server whose state directory is on a file system
# of its own (a 256 KiB tmpfs, mounted in a mount namespace of the test's:
# `unshare --user --map-root-user --mount`, no privilege needed where the
# kernel allows user namespaces). Filling it makes CreateSession and
# Advance answer RESOURCE_EXHAUSTED, saying the store is out of space
# (gRPC's code for "the entire file system is out of space", which clients
# do not retry), the operator's log naming the store's path; nothing is
# lost (no step applied in memory that the store lacks; a restart restores
# every session); once space is freed both work again.
set -euo pipefail
bin=$1
if [ "${2:-}" != "--inside" ]; then
  if ! unshare --user --map-root-user --mount true 2>/dev/null; then
    echo "SKIP: this kernel refuses an unprivileged mount namespace (unshare)"
    exit 77
  fi
  exec unshare --user --map-root-user --mount "$0" "$bin" --inside
fi
source "$(dirname "$0")/server_lib.sh"
fs=$tmp/fs
mkdir -p "$fs"
mount -t tmpfs -o size=256k tmpfs "$fs"
trap '[ -n "$server_pid" ] && kill -9 "$server_pid" 2>/dev/null; umount "$fs" 2>/dev/null; cleanup' EXIT
# Ballast that the test frees later: the space an operator would clear.
dd if=/dev/zero of="$fs/ballast" bs=1k count=64 status=none

start_server_on_fs() {
  rm -f "$tmp/server.out" "$tmp/server.err"
  "$bin/pomcpe-server" --address=127.0.0.1:0 --state_dir="$fs/state" >"$tmp/server.out" \
    2>"$tmp/server.err" &
  server_pid=$!
  local deadline=$((SECONDS + 20))
  address=
  while [ "$SECONDS" -lt "$deadline" ] && [ -z "$address" ]; do
    [ -s "$tmp/server.out" ] && address=$(sed -n '1s/^listening on //p' "$tmp/server.out")
    sleep 0.05
  done
  [ -n "$address" ] || fail "server printed no address: $(cat "$tmp/server.err")"
}
cli() { timeout 30 "$bin/pomcpe" --server="$address" --retry_for=0s "$@"; }

start_server_on_fs
first=$(cli create tiger --particles=500 | tail -1)
cli advance "$first" listen tiger_left >/dev/null || fail "the first Advance"
sessions=("$first")
full=
for _ in $(seq 1 400); do
  rc=0
  out=$(cli create tiger --particles=2000 2>&1) || rc=$?
  if [ $rc -ne 0 ]; then full=$out; break; fi
  sessions+=("$(tail -1 <<<"$out")")
done
[ -n "$full" ] || fail "the store never filled"
grep -q "^error: RESOURCE_EXHAUSTED: the server's session store is out of space: its insert failed (database or disk is full)" <<<"$full" ||
  fail "a full store's CreateSession: $full"
grep -q "store error: the session store sqlite:$fs/state/sessions.db is out of space" "$tmp/server.err" ||
  fail "the log does not name the full store: $(tail -3 "$tmp/server.err")"

# Fill what a failed insert may have left, then an Advance: refused, not applied.
for _ in 1 2 3; do cli create tiger --particles=2000 >/dev/null 2>&1 || true; done
rc=0
out=$(cli advance "$first" listen tiger_left 2>&1) || rc=$?
if [ $rc -eq 0 ]; then
  echo "note: the Advance found room (the step's record may fit in a freed page)"
  steps=2
else
  grep -q "RESOURCE_EXHAUSTED: .*session store is out of space" <<<"$out" ||
    fail "a full store's Advance: $out"
  steps=1
fi
got=$(cli sessions "$first" --json | grep -o '"steps": *[0-9]*' | grep -o '[0-9]*$')
[ "$got" = "$steps" ] || fail "session $first is at step $got, not $steps"

# Nothing lost: a restart restores every session created.
stop_server
start_server_on_fs
for s in "${sessions[@]}"; do
  cli belief "$s" >/dev/null || fail "session $s was not restored"
done
got=$(cli sessions "$first" --json | grep -o '"steps": *[0-9]*' | grep -o '[0-9]*$')
[ "$got" = "$steps" ] || fail "after the restart session $first is at step $got, not $steps"

# Space freed: both work again.
rm "$fs/ballast"
cli create tiger --particles=500 >/dev/null || fail "CreateSession once space was freed"
cli advance "$first" listen tiger_left >/dev/null || fail "Advance once space was freed"
stop_server
echo "disk full: ${#sessions[@]} sessions stored before the file system filled; ok"
