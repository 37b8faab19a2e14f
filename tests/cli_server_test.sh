#!/usr/bin/env bash
# End to end through the binaries: pomcpe-server on a free loopback port, the
# CLI's subcommands (output, JSON, error codes), `pomcpe run` giving the same
# numbers as pomcpe-experiment for the same seed, and a clean exit 0 on
# SIGTERM. Bounded: every step has a timeout.
set -euo pipefail
bin=$1
models=$(cd "$(dirname "$0")/../models" && pwd)
source "$(dirname "$0")/server_lib.sh"

# --help lists each binary's own flags with their defaults.
help_names() {  # help_names BINARY FLAG...
  local text
  text=$(timeout 10 "$bin/$1" --help 2>&1 || true)
  shift
  for flag in "$@"; do
    grep -q -- "--$flag (" <<<"$text" || fail "--help does not list --$flag"
  done
  grep -q "default: " <<<"$text" || fail "--help lists no defaults"
}
help_names pomcpe-server address max_sessions max_model_bytes session_store deadline_margin \
  stalled_stream_timeout
help_names pomcpe server json budget retry_for episodes
help_names pomcpe-experiment domain episodes grid seed trace tree_dot
help_names pomcpe-load sessions budget_ms deadline_ms overshoot_samples

tag=$(dirname "$bin")/examples/plugins/tag/tag.so
light_dark=$(dirname "$bin")/examples/plugins/light_dark/light_dark.so
start_server --v=1 --models_dir="$models" --domain_plugins="$tag,$light_dark"
cli() { timeout 60 "$bin/pomcpe" --server="$address" "$@"; }

# What a newcomer types wrong is answered with what to type instead: a
# session by its id alone, `sessions` with nothing to list, and `run` on a
# plugin's domain the client has not loaded (it simulates the world itself).
out=$(cli plan 0123456789abcdef0123456789abcdef 2>&1) && fail "a session without its token: $out"
grep -q 'SESSION is the handle ID:TOKEN' <<<"$out" || fail "a session without its token: $out"
out=$(cli sessions 2>&1) && fail "sessions without a handle: $out"
grep -q 'sessions takes SESSION... (the handles ID:TOKEN' <<<"$out" || fail "sessions: $out"
out=$(cli run --domain=tag --episodes=1 --sims_per_step=10 --leaf_value=rollout 2>&1) && fail "run without the plugin: $out"
grep -q "the server serves domain 'tag'.*--domain_plugins=PATH" <<<"$out" ||
  fail "run without the plugin: $out"
# Rollouts: this checks the plugin, not Tag's belief bound, whose build can
# outlast --max_model_load_time in a sanitizer build.
cli run --domain=tag --domain_plugins="$tag" --episodes=1 --sims_per_step=50 --max_steps=5 --leaf_value=rollout \
  >/dev/null || fail "run with the plugin"

[ "$(cli health)" = SERVING ] || fail "health"
cli domains | grep -q '^long_hallway:' || fail "domains"
cli describe rocksample --params=n=7,k=8 | grep -q 'check_7' || fail "describe"
session=$(cli create long_hallway --params=start=E --seed=5)
[ ${#session} -eq 65 ] || fail "create printed '$session' (want ID:TOKEN)"
cli plan "$session" --budget=50ms | grep -q '^best action: ' || fail "plan"
cli tree "$session" | grep -q '^b root  n=' || fail "tree as text"
cli tree "$session" --depth=1 | grep -q '^  a forward  n=' || fail "tree lists the root's actions"
cli tree "$session" --format=dot | grep -q '^digraph pomcpe_tree {' || fail "tree as dot"
# Graphviz itself must accept it (scripts/setup installs graphviz).
svg=$(cli tree "$session" --format=dot --depth=3 | dot -Tsvg) || fail "dot renders the tree"
[[ $svg == *'<svg'* ]] || fail "dot renders the tree as svg"
cli tree "$session" --format=json | /usr/bin/python3 -c \
  'import json,sys; t=json.load(sys.stdin); assert t["nodes"][0]["kind"] == "BELIEF"' ||
  fail "tree as json"
cli tree "$session" --format=svg >/dev/null 2>&1 && fail "tree --format=svg accepted"
cli plan "$session" --sims=500 --budget=0s --json | grep -q '"best_action_name"' || fail "plan --json"
# From E the agent knows where it is but not which side the star is on: two
# states, about half the particles each.
belief=$(cli belief "$session")
grep -q '^entropy 0\.6[0-9]* nats, 1000 particles, 2 distinct states$' <<<"$belief" ||
  fail "belief: $belief"
for world in R L; do
  grep -Eq "^ +0\.(4|5)[0-9]{3}  $world/E/west$" <<<"$belief" || fail "belief lacks $world/E/west: $belief"
done
cli sessions "$session" | grep -q "${session%%:*}" || fail "sessions"
# An id without its token is a usage error (exit 2) that says what to pass;
# the server's own refusal of a call without the token is UNAUTHENTICATED
# (tests/service_access_test.cc).
set +e
cli plan "${session%%:*}" --budget=10ms 2>"$tmp/e0"; rc0=$?
set -e
[ $rc0 -eq 2 ] && grep -q 'SESSION is the handle ID:TOKEN' "$tmp/e0" ||
  fail "an id without its token: $rc0 $(cat "$tmp/e0")"

# Errors: status code and message on stderr, exit 1; the session unchanged.
set +e
cli advance "$session" jump walls_none 2>"$tmp/e1"; rc1=$?
cli plan nosuchsession:nosuchtoken --budget=10ms 2>"$tmp/e2"; rc2=$?
cli plan "$session" --budget=-1s 2>"$tmp/e3"; rc3=$?
cli bogus 2>/dev/null; rc4=$?
set -e
[ $rc1 -eq 1 ] && grep -q 'INVALID_ARGUMENT: unknown action' "$tmp/e1" || fail "bad action: $rc1 $(cat "$tmp/e1")"
[ $rc2 -eq 1 ] && grep -q 'NOT_FOUND' "$tmp/e2" || fail "unknown session: $rc2"
[ $rc3 -eq 1 ] && grep -q 'INVALID_ARGUMENT' "$tmp/e3" || fail "negative budget: $rc3"
[ $rc4 -eq 2 ] || fail "unknown command exit $rc4"
cli delete "$session" >/dev/null || fail "delete"

# The same seed gives the same episodes over gRPC as in-process.
args=(--domain=long_hallway --params=k1=1,k2=1 --episodes=4 --sims_per_step=500 --seed=3 --json)
remote=$(cli run "${args[@]}" --parallel=2)
local=$(timeout 120 "$bin/pomcpe-experiment" "${args[@]}")
key() { echo "$1" | grep -o "\"$2\":[^,]*"; }
# The summary reports the planner's settings in force, as the server
# resolved them (c, e, the leaf value, the recommendation), not the NaN and
# auto it was asked with.
for k in mean_discounted mean_cumulative success_rate mean_steps c e leaf_value recommendation; do
  [ "$(key "$remote" $k)" = "$(key "$local" $k)" ] || fail "run vs experiment differ on $k: $remote / $local"
done
grep -q '"leaf_value":"belief_bound"' <<<"$remote" || fail "run reports no leaf value in force: $remote"

# Vector observations (Light Dark): describe says so, advance takes
# --observation_values (and refuses a name or both forms), the tree shows
# widened nodes named by their values, and run plays episodes through the
# server with the same returns as in-process.
cli describe light_dark | grep -q '^observations: vectors of 1 values' || fail "describe light_dark"
session=$(cli create light_dark --seed=2)
cli plan "$session" --sims=2000 --budget=0s | grep -q '^best action: ' || fail "plan light_dark"
tree=$(cli tree "$session" --depth=2)
grep -Eq '^ +b o=\(-?[0-9.e+-]+\)  n=[0-9]+  particles=[0-9]+ weighted \(worth [0-9.]+\)$' <<<"$tree" ||
  fail "tree shows no widened node: $(head -5 <<<"$tree")"
set +e
cli advance "$session" move+1 position 2>"$tmp/e6"; rc6=$?
cli advance "$session" move+1 3 --observation_values=10 2>"$tmp/e7"; rc7=$?
cli advance "$session" move+1 --observation_values=10,x 2>"$tmp/e8"; rc8=$?
set -e
[ $rc6 -eq 1 ] && grep -q 'give them as observation_values' "$tmp/e6" || fail "advance by name: $rc6 $(cat "$tmp/e6")"
[ $rc7 -eq 2 ] && grep -q 'not both' "$tmp/e7" || fail "advance with both: $rc7 $(cat "$tmp/e7")"
[ $rc8 -eq 2 ] && grep -q "'x' is not a finite number" "$tmp/e8" || fail "advance with x: $rc8 $(cat "$tmp/e8")"
cli advance "$session" move+1 --observation_values=10 | grep -q '^step 1$' || fail "advance with values"
cli belief "$session" | grep -Eq '^ +(1\.0000|0\.99[0-9]{2})  at 10$' || fail "belief after the light: $(cli belief "$session")"
cli delete "$session" >/dev/null
args=(--domain=light_dark --episodes=2 --sims_per_step=300 --max_steps=40 --seed=6 --json)
remote=$(cli run "${args[@]}" --domain_plugins="$light_dark")
local=$(timeout 120 "$bin/pomcpe-experiment" "${args[@]}" --domain_plugins="$light_dark")
for k in mean_discounted mean_cumulative mean_steps k_observation; do
  [ "$(key "$remote" $k)" = "$(key "$local" $k)" ] || fail "light_dark run vs experiment differ on $k: $remote / $local"
done

# .pomdp models: inline from the client, by path under --models_dir, and a
# built-in exported by pomcpe-experiment; run plays the same episodes as the
# in-process runner.
cli describe pomdp_file --model_file="$models/tiger.95.pomdp" | grep -q '^states: tiger-left, tiger-right' \
  || fail "describe --model_file"
session=$(cli create pomdp_file --params=path=shuttle.95.pomdp)
[ ${#session} -eq 65 ] || fail "create by path printed '$session'"
cli delete "$session" >/dev/null
args=(--episodes=3 --sims_per_step=300 --max_steps=30 --seed=4 --json)
remote=$(cli run --model_file="$models/tiger.95.pomdp" "${args[@]}")
local=$(timeout 120 "$bin/pomcpe-experiment" --domain=pomdp_file --params=path="$models/tiger.95.pomdp" "${args[@]}")
for k in mean_discounted mean_cumulative; do
  [ "$(key "$remote" $k)" = "$(key "$local" $k)" ] || fail "file run vs experiment differ on $k: $remote / $local"
done
timeout 60 "$bin/pomcpe-experiment" --domain=long_hallway --export_pomdp="$tmp/lh.pomdp" 2>/dev/null
cli run --model_file="$tmp/lh.pomdp" --episodes=1 --sims_per_step=200 --max_steps=5 >/dev/null || fail "run exported"

# A small bounded load (pomcpe-load, the one load generator): every Plan
# answers, the overshoot is reported.
load=$(timeout 60 "$bin/pomcpe-load" --server="$address" --sessions=3 --rounds=4 --budget_ms=10) ||
  fail "load"
grep -q 'over p99' <<<"$load" || fail "load reported no overshoot: $load"

# One log line per RPC went to stderr.
grep -q 'rpc method=Plan session=' "$tmp/server.err" || fail "no RPC log lines"
stop_server
# A server-wide token: Planner calls need it, health checks do not.
printf 'cli-test-token-0123456789\n' > "$tmp/token"
start_server --auth_token_file="$tmp/token"
[ "$(cli health)" = SERVING ] || fail "health with a server token"
set +e
cli domains 2>"$tmp/e5"; rc5=$?
set -e
[ $rc5 -eq 1 ] && grep -q UNAUTHENTICATED "$tmp/e5" || fail "no token: $rc5 $(cat "$tmp/e5")"
cli domains --auth_token_file="$tmp/token" | grep -q '^tiger:' || fail "with the token"
session=$(cli create tiger --auth_token_file="$tmp/token")
cli plan "$session" --sims=50 --budget=0s --auth_token_file="$tmp/token" | grep -q '^best action: ' \
  || fail "plan with both tokens"
stop_server
echo "cli_server_test: ok"
