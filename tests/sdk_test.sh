#!/usr/bin/env bash
# The SDK from outside: `cmake --install` the build to a temporary prefix,
# build examples/plugins/tag and examples/plugins/laser_tag against that
# prefix alone (copies of the examples' directories, no path into the source
# tree), start the installed pomcpe-server with both plugins on loopback,
# create a Tag and a LaserTag session through the installed CLI, plan and
# advance them, play a few episodes with `pomcpe run`, and check that a
# missing plugin stops the server at start-up. Bounded: small budgets, 2-3
# episodes.
#   tests/sdk_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build_dir=$1
source_dir=$2
bin=$build_dir/bin
. "$(dirname "$0")/server_lib.sh"
prefix=$tmp/prefix
cmake --install "$build_dir" --prefix "$prefix" >"$tmp/install.log" || fail "install: $(cat "$tmp/install.log")"
for f in include/pomcpe/model.h include/pomcpe/random.h include/pomcpe/plugin.h \
         lib/cmake/pomcpe/pomcpe-config.cmake lib/cmake/pomcpe/pomcpe-config-version.cmake \
         bin/pomcpe-server bin/pomcpe share/pomcpe/examples/plugins/tag/CMakeLists.txt \
         share/pomcpe/examples/plugins/laser_tag/laser_tag.cc share/pomcpe/models/tiger.95.pomdp \
         share/pomcpe/models/SOURCES.md; do
  [ -e "$prefix/$f" ] || fail "the install has no $f"
done

# The SDK says its version: 3.x answers find_package(pomcpe 3), not 4.
mkdir -p "$tmp/version"
for want in 3 4; do
  printf '%s\n' 'cmake_minimum_required(VERSION 3.25)' 'project(probe LANGUAGES CXX)' \
    "find_package(pomcpe $want CONFIG REQUIRED)" 'message(STATUS "pomcpe version ${pomcpe_VERSION}")' \
    >"$tmp/version/CMakeLists.txt"
  rc=0
  cmake -S "$tmp/version" -B "$tmp/version/build-$want" -DCMAKE_PREFIX_PATH="$prefix" \
    >"$tmp/version/$want.log" 2>&1 || rc=$?
  if [ "$want" = 3 ]; then
    [ "$rc" -eq 0 ] || fail "find_package(pomcpe 3): $(cat "$tmp/version/$want.log")"
    grep -q "pomcpe version 3\." "$tmp/version/$want.log" ||
      fail "no version: $(cat "$tmp/version/$want.log")"
  else
    [ "$rc" -ne 0 ] || fail "find_package(pomcpe 4) found the 3.x SDK"
  fi
done

# The flags of the build under test (a sanitizer build's), so the plugins
# match the server that loads them.
flags=$(sed -n 's/^CMAKE_CXX_FLAGS:[A-Z]*=//p' "$build_dir/CMakeCache.txt")
# The examples as the prefix holds them, built with no build type, as their
# READMEs' commands are written: optimised all the same.
for example in tag laser_tag; do
  cp -r "$prefix/share/pomcpe/examples/plugins/$example" "$tmp/$example-src"
  cmake -S "$tmp/$example-src" -B "$tmp/$example-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_CXX_FLAGS="$flags" >"$tmp/configure.log" 2>&1 ||
    fail "configure $example: $(cat "$tmp/configure.log")"
  cmake --build "$tmp/$example-build" >"$tmp/build.log" 2>&1 ||
    fail "build $example: $(cat "$tmp/build.log")"
  [ -f "$tmp/$example-build/$example.so" ] || fail "no $example.so: $(cat "$tmp/build.log")"
  grep -q "$source_dir" "$tmp/$example-build/build.ninja" &&
    fail "the $example plugin's build reads the source tree"
  grep -q -- "-O2" "$tmp/$example-build/build.ninja" ||
    fail "the $example plugin built without a build type is not optimised"
done
plugin=$tmp/tag-build/tag.so
laser=$tmp/laser_tag-build/laser_tag.so

bin=$prefix/bin
start_server --domain_plugins="$plugin,$laser"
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

# LaserTag: 59 290 001 observations, too many to list; the CLI names them.
described=$(cli describe laser_tag)
grep -q '^observations: 59290001 (too many to list)' <<<"$described" ||
  fail "describe laser_tag: $described"
cli describe laser_tag --json | grep -q '"num_observations":59290001' || fail "describe --json"
session=$(cli create laser_tag --params=robot_start=0:0 --seed=4)
cli plan "$session" --sims=300 --budget=0s >/dev/null || fail "plan laser_tag"
# West keeps the robot in (0,0), where every beam may read 0 whatever the
# opponent does: the planner must resample by the likelihood to follow it.
cli advance "$session" west n0_e0_s0_w0_ne0_se0_sw0_nw0 >/dev/null ||
  fail "advance laser_tag by an observation name"
out=$(cli advance "$session" west n9_e0_s0_w0_ne0_se0_sw0_nw0 2>&1) && fail "an unknown name: $out"
grep -q 'unknown observation' <<<"$out" || fail "unknown observation message: $out"
cli run --domain=laser_tag --domain_plugins="$laser" --episodes=2 --sims_per_step=200 \
  --max_steps=20 --json >"$tmp/run.json" || fail "run laser_tag: $(cat "$tmp/run.json")"
grep -q '"episodes":2' "$tmp/run.json" || fail "laser_tag run: $(cat "$tmp/run.json")"
# The C++ client library as installed (pomcpe::client): the example agent
# built from the prefix alone plays Tiger against the server.
cp -r "$prefix/share/pomcpe/examples/agents/cpp" "$tmp/agent-src"
cmake -S "$tmp/agent-src" -B "$tmp/agent-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >"$tmp/agent.log" 2>&1 ||
  fail "configure the C++ agent: $(cat "$tmp/agent.log")"
cmake --build "$tmp/agent-build" >"$tmp/agent.log" 2>&1 || fail "build the C++ agent: $(cat "$tmp/agent.log")"
grep -q "$source_dir" "$tmp/agent-build/build.ninja" && fail "the C++ agent's build reads the source tree"
played=$("$tmp/agent-build/tiger_agent" --server="$address" --episodes=2 --steps=8 --sims=500) ||
  fail "the C++ agent: $played"
grep -q '^episode 1: return .* in 8 steps$' <<<"$played" || fail "the C++ agent: $played"
grep -q '^doors: ' <<<"$played" || fail "the C++ agent: $played"

# The Python package as installed: the example agent from the prefix, in an
# environment that holds nothing but the package's directory on the path.
pydir=$(/usr/bin/python3 -c 'import sys; print("lib/python%d.%d/dist-packages" % sys.version_info[:2])')
[ -f "$prefix/$pydir/pomcpe/__init__.py" ] && [ -f "$prefix/$pydir/pomcpe/v1/planner_service_pb2.py" ] ||
  fail "the install has no Python package pomcpe in $pydir"
agent=$(cd "$tmp" && env -i PATH=/usr/bin:/bin PYTHONPATH="$prefix/$pydir" /usr/bin/python3 \
  "$prefix/share/pomcpe/examples/python/agent.py" --server="$address" --episodes=1 --sims=1000 2>&1) ||
  fail "the installed agent: $agent"
grep -q 'sessions left: 0' <<<"$agent" || fail "the installed agent: $agent"
grep -q "$source_dir" <<<"$(env -i PATH=/usr/bin:/bin PYTHONPATH="$prefix/$pydir" /usr/bin/python3 -c \
  'import pomcpe, pomcpe.v1.planner_service_pb2 as pb; print(pomcpe.__file__, pb.__file__)')" &&
  fail "the installed package reads the source tree"
stop_server

# A plugin that is not there stops the server before it serves.
rc=0
"$bin/pomcpe-server" --address=127.0.0.1:0 --state_dir="$tmp/state2" \
  --domain_plugins="$tmp/missing.so" >"$tmp/out2" 2>"$tmp/err2" || rc=$?
[ "$rc" -eq 2 ] || fail "a missing plugin: exit $rc, want 2"
grep -q "domain plugin $tmp/missing.so: no such file" "$tmp/err2" || fail "message: $(cat "$tmp/err2")"
echo "PASS: the SDK builds Tag out of the tree and the server plans with it"
