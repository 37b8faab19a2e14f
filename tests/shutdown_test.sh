#!/usr/bin/env bash
# SIGTERM while 16 sessions are planning 20 s budgets: the server gives the
# calls its 2 s of grace, cancels them, and exits 0 within a few seconds;
# every client gets an answer or an error, none hangs. Loopback, bounded.
set -euo pipefail
bin=$1
source "$(dirname "$0")/server_lib.sh"

start_server
# No retries: a call the shutdown cancels must come back as the error it is
# (UNAVAILABLE), not be tried again against a server that has gone.
cli() { timeout 30 "$bin/pomcpe" --server="$address" --timeout=25s --retry_for=0s "$@"; }

clients=()
for i in $(seq 16); do
  session=$(cli create long_hallway --params=k1=2,k2=2 --seed="$i")
  cli plan "$session" --budget=20s >"$tmp/plan$i" 2>&1 &
  clients+=($!)
done
sleep 1
start=$(date +%s%N)
stop_server
elapsed_ms=$(( ($(date +%s%N) - start) / 1000000 ))
[ $elapsed_ms -lt 6000 ] || fail "shutdown took $elapsed_ms ms"
for pid in "${clients[@]}"; do
  client_rc=0; wait "$pid" || client_rc=$?
  [ $client_rc -ne 124 ] || fail "a client hung until its timeout"
done
echo "shutdown_test: ok ($elapsed_ms ms)"
