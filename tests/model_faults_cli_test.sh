#!/usr/bin/env bash
# A plugin's model that throws, through the binaries: pomcpe-experiment and
# `pomcpe run` end with their error exit code and a message naming the
# domain and the exception (not an abort), and a pomcpe-server searching on several threads
# (root trees, a shared tree, background searches) answers INTERNAL and
# lives on to serve the next call. Bounded: every step has a timeout.
set -euo pipefail
bin=$1
plugin=$2
source "$(dirname "$0")/server_lib.sh"

expect_fault() {  # expect_fault WHAT RC OUTPUT
  # The tools' error exits (pomcpe-experiment's 2, pomcpe's 1), not an abort's 134.
  [ "$2" -eq 1 ] || [ "$2" -eq 2 ] || fail "$1: exit code $2: $3"
  grep -q "domain 'faulty_tiger': .*threw std::runtime_error 'injected fault'" <<<"$3" ||
    fail "$1: no fault named in: $3"
}

# The experiment runner, its search on two threads and two episodes at once.
rc=0
out=$(timeout 60 "$bin/pomcpe-experiment" --domain_plugins="$plugin" --domain=faulty_tiger \
  --params=throw_in=step,after=20000 --episodes=4 --threads=2 --search_threads=2 \
  --sims_per_step=2000 --leaf_value=rollout 2>&1) || rc=$?
expect_fault pomcpe-experiment "$rc" "$out"

for mode in "--search_threads=2 --parallel_search=root_trees" \
            "--search_threads=2 --parallel_search=shared_tree"; do
  for background in false true; do
    start_server --domain_plugins="$plugin" --background_searches=$background
    rc=0
    # shellcheck disable=SC2086 # $mode is two flags
    out=$(timeout 60 "$bin/pomcpe" --server="$address" run --domain_plugins="$plugin" \
      --domain=faulty_tiger --params=throw_in=step,after=20000,instance="$mode$background" \
      --episodes=2 --sims_per_step=2000 --leaf_value=rollout $mode 2>&1) || rc=$?
    expect_fault "pomcpe run $mode background=$background" "$rc" "$out"
    kill -0 "$server_pid" 2>/dev/null || fail "the server died ($mode, background=$background)"
    timeout 30 "$bin/pomcpe" --server="$address" domains >/dev/null ||
      fail "the server answers nothing after the fault ($mode, background=$background)"
    grep -q "domain \\\\'faulty_tiger\\\\': a search threw" "$tmp/server.err" ||
      fail "the server logged no fault at the default verbosity: $(cat "$tmp/server.err")"
    stop_server
  done
done
echo "model faults through the binaries: ok"
