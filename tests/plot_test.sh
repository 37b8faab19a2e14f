#!/usr/bin/env bash
# scripts/plot draws every figure from results made here by the real tools:
# tiny pomcpe-experiment grids for the return curves, the search_threads
# bars and the before-after bars, and pomcpe-load against a pomcpe-server
# on loopback for the overshoot distribution. Each PNG must be written and
# be a PNG. Bounded:
# a few seconds of episodes, 3 rounds of load.
#   tests/plot_test.sh BUILD/bin SOURCE_DIR
set -euo pipefail
bin=$1
source_dir=$2
. "$(dirname "$0")/server_lib.sh"
results=$tmp/results
mkdir -p "$results/curves" "$results/bench" "$results/files"
exp=("$bin/pomcpe-experiment" --episodes=2 --threads=2 --json)
for a in pomcp pomcpe; do
  for p in k1=1,k2=1 k1=1,k2=1,start=E k1=2,k2=2; do
    "${exp[@]}" --params="$p" --algorithm=$a --max_steps=30 --grid='sims_per_step=20,60' \
      >>"$results/curves/hallway-sims.jsonl"
    "${exp[@]}" --params="$p" --algorithm=$a --max_steps=30 --sims_per_step=0 \
      --grid='time_per_step_ms=0.5,1' >>"$results/curves/hallway-time.jsonl"
  done
  for f in tiger.95 4x3.95 paint.95 hallway; do
    "${exp[@]}" --domain=pomdp_file --params="path=$source_dir/models/$f.pomdp" --algorithm=$a \
      --max_steps=5 --grid='sims_per_step=20,60' >>"$results/curves/files-sims.jsonl"
  done
done
# scripts/before-after's rows: the simulations of its table, a few steps;
# relative paths, which its references are keyed by.
for a in pomcp pomcpe; do
  (cd "$source_dir" && "${exp[@]}" --domain=pomdp_file --params=path=models/tiger.95.pomdp \
    --algorithm=$a --max_steps=3 --sims_per_step=10000 --leaf_value=belief_bound) \
    >>"$results/files/classic-belief-bound.jsonl"
done
# and its RockSample rows at a time per step (scripts/reproduce rocksample-timed's file).
mkdir -p "$results/planner/rocksample-timed"
"${exp[@]}" --domain=rocksample --params=n=7,k=8 --algorithm=pomcp --max_steps=3 --sims_per_step=0 \
  --time_per_step_ms=1 >"$results/planner/rocksample-timed/7-8-t1-pomcp.jsonl"
table=$("$source_dir/scripts/before-after" "$results") || fail "scripts/before-after failed"
grep -q '^| rocksample n=7,k=8, 1 ms per step, search_threads=1 | 20.71 | not run | [0-9.-]* ± ' <<<"$table" ||
  fail "scripts/before-after has no row for RockSample at a time per step: $table"
for run in "1 root_trees" "2 root_trees" "2 shared_tree"; do
  set -- $run
  "${exp[@]}" --max_steps=10 --sims_per_step=0 --time_per_step_ms=1 --search_threads="$1" \
    --parallel_search="$2" >>"$results/bench/parallel.jsonl"
done
# The continuous figure: Light Dark (the plugin the build makes) at two
# times per step.
mkdir -p "$results/continuous"
light_dark=$(dirname "$bin")/examples/plugins/light_dark/light_dark.so
for a in pomcp pomcpe; do
  "${exp[@]}" --domain_plugins="$light_dark" --domain=light_dark --algorithm=$a --max_steps=5 \
    --sims_per_step=0 --grid='time_per_step_ms=1,2' >>"$results/continuous/light_dark-time.jsonl"
done
start_server
for sessions in 1 2; do
  "$bin/pomcpe-load" --server="$address" --sessions=$sessions --rounds=3 --budget_ms=5 \
    --overhead_samples=0 --json --overshoot_samples |
    sed 's/^{/{"search_slots": 0, /' >>"$results/bench/load.jsonl"
done
stop_server
grep -q '"overshoot_ms": \[' "$results/bench/load.jsonl" || fail "pomcpe-load listed no overshoots"

"$source_dir/scripts/plot" "$results" "$tmp/images" >"$tmp/plot.out" 2>"$tmp/plot.err" ||
  fail "scripts/plot: $(cat "$tmp/plot.err")"
grep -q skipped "$tmp/plot.err" && fail "scripts/plot skipped a figure: $(cat "$tmp/plot.err")"
for png in hallway-return-vs-sims hallway-return-vs-time files-return-vs-sims plan-overshoot \
           search-threads before-after continuous-return-vs-time; do
  f=$tmp/images/$png.png
  [ -s "$f" ] || fail "$png.png not written"
  [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$png.png is not a PNG"
done
echo "PASS: scripts/plot drew 7 figures"
