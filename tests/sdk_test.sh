#!/usr/bin/env bash
# The SDK from outside: `cmake --install` the build to a temporary prefix,
# build examples/plugins/tag against that prefix alone (a copy of the
# example's directory, no path into the source tree), start the installed
# pomcpe-server with the plugin on loopback, create a Tag session through
# the installed CLI, plan and advance it, play a few episodes with
# `pomcpe run`, and check that a missing plugin stops the server at
# start-up. Bounded: small budgets, 3 episodes.
#   tests/sdk_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build_dir=$1
source_dir=$2
bin=$build_dir/bin
. "$(dirname "$0")/server_lib.sh"
prefix=$tmp/prefix
cmake --install "$build_dir" --prefix "$prefix" >"$tmp/install.log" || fail "install: $(cat "$tmp/install.log")"
for f in include/pomcpe/model.h include/pomcpe/random.h include/pomcpe/plugin.h \
         lib/cmake/pomcpe/pomcpe-config.cmake bin/pomcpe-server bin/pomcpe; do
  [ -e "$prefix/$f" ] || fail "the install has no $f"
done

cp -r "$source_dir/examples/plugins/tag" "$tmp/tag-src"
# The flags of the build under test (a sanitizer build's), so the plugin
# matches the server that loads it.
flags=$(sed -n 's/^CMAKE_CXX_FLAGS:[A-Z]*=//p' "$build_dir/CMakeCache.txt")
cmake -S "$tmp/tag-src" -B "$tmp/tag-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_FLAGS="$flags" >"$tmp/configure.log" 2>&1 || fail "configure: $(cat "$tmp/configure.log")"
cmake --build "$tmp/tag-build" >"$tmp/build.log" 2>&1 || fail "build: $(cat "$tmp/build.log")"
plugin=$tmp/tag-build/tag.so
[ -f "$plugin" ] || fail "no tag.so: $(cat "$tmp/build.log")"
grep -q "$source_dir" "$tmp/tag-build/build.ninja" && fail "the plugin's build reads the source tree"

bin=$prefix/bin
start_server --domain_plugins="$plugin"
cli() { "$bin/pomcpe" --server="$address" --timeout=60s "$@"; }
cli domains | grep -q '^tag:' || fail "ListDomains has no tag"
described=$(cli describe tag)
for name in north tag robot_at_0 opponent_here; do
  grep -q "$name" <<<"$described" || fail "describe tag names no $name: $described"
done
session=$(cli create tag --seed=3)
cli plan "$session" --sims=500 --budget=0s | grep -q '^best action: ' || fail "plan"
# The robot starts anywhere: a robot that was in cell 0 sees one of these
# after each action (north to 10, east to 1, the others stay in 0).
action=$(cli plan "$session" --sims=500 --budget=0s --json | /usr/bin/python3 -c \
  'import json,sys; print(json.load(sys.stdin)["best_action_name"])')
case $action in north) seen=robot_at_10 ;; east) seen=robot_at_1 ;; *) seen=robot_at_0 ;; esac
cli advance "$session" "$action" "$seen" >/dev/null || fail "advance $action $seen"
cli plan "$session" --sims=500 --budget=0s | grep -q '^best action: ' || fail "plan after advance"
cli run --domain=tag --domain_plugins="$plugin" --episodes=3 --sims_per_step=300 \
  --max_steps=30 --json >"$tmp/run.json" || fail "run: $(cat "$tmp/run.json")"
grep -q '"episodes":3' "$tmp/run.json" || fail "run played no 3 episodes: $(cat "$tmp/run.json")"
stop_server

# A plugin that is not there stops the server before it serves.
rc=0
"$bin/pomcpe-server" --address=127.0.0.1:0 --state_dir="$tmp/state2" \
  --domain_plugins="$tmp/missing.so" >"$tmp/out2" 2>"$tmp/err2" || rc=$?
[ "$rc" -eq 2 ] || fail "a missing plugin: exit $rc, want 2"
grep -q "domain plugin $tmp/missing.so: no such file" "$tmp/err2" || fail "message: $(cat "$tmp/err2")"
echo "PASS: the SDK builds Tag out of the tree and the server plans with it"
