#!/usr/bin/env bash
# Results at a simulation budget are bit-identical to the recorded ones
# (tests/golden/planner.tsv): for each configuration below, pomcpe-experiment
# plays a few seeded episodes and the test compares the mean discounted and
# cumulative returns, the mean steps, the success rate and the model steps
# per simulation, printed with 17 significant digits, with what was
# recorded. The model-step count alone changes when any simulation takes
# another path, so a restructure of the search that changes nothing passes,
# and one that changes a single tie-break fails. A change meant to alter
# results regenerates the file and says so in its commit:
#   tests/golden_test.sh BIN_DIR SOURCE_DIR --update
set -euo pipefail
bin=$1
source_dir=$2
update=${3:-}
golden=$source_dir/tests/golden/planner.tsv
plugins=$(dirname "$bin")/examples/plugins
models=$source_dir/models

# name | pomcpe-experiment arguments (each configuration a few seconds). Each
# but the *_default ones names its leaf value, so that a change of the
# default changes none of them; those follow the defaults.
configs=(
  "hallway_pomcpe|--params=k1=1,k2=1 --sims_per_step=2000 --episodes=6 --leaf_value=rollout"
  "hallway_pomcp|--params=k1=1,k2=1 --algorithm=pomcp --sims_per_step=2000 --episodes=6 --leaf_value=rollout"
  "hallway_thesis|--params=k1=2,k2=2 --variant=thesis --c=100 --e=500 --sims_per_step=2000 --episodes=4 --leaf_value=rollout"
  "hallway_shaping|--params=k1=1,k2=1,start=E --shaping=5 --entropy_decay=ucb --recommendation=q_visited --sims_per_step=1500 --episodes=4 --leaf_value=rollout"
  "hallway_few_particles|--params=k1=1,k2=1 --particles=100 --sims_per_step=3000 --episodes=4 --leaf_value=rollout"
  "tiger_pomcpe|--domain=tiger --params=rollout=random --max_steps=30 --sims_per_step=2000 --episodes=6 --leaf_value=rollout"
  "tiger_pomcp_threads|--domain=tiger --params=rollout=random --algorithm=pomcp --max_steps=30 --sims_per_step=2000 --episodes=4 --search_threads=2 --leaf_value=rollout"
  "rocksample_pomcp|--domain=rocksample --params=n=7,k=8 --algorithm=pomcp --sims_per_step=1000 --episodes=3 --leaf_value=rollout"
  "rocksample_pomcpe_threads|--domain=rocksample --params=n=7,k=8 --sims_per_step=1000 --episodes=3 --search_threads=2 --leaf_value=rollout"
  "file_tiger95|--domain=pomdp_file --params=path=$models/tiger.95.pomdp --max_steps=90 --sims_per_step=1000 --episodes=4 --leaf_value=rollout"
  "file_4x3_random|--domain=pomdp_file --params=path=$models/4x3.95.pomdp,rollout=random --max_steps=90 --sims_per_step=1000 --episodes=3 --leaf_value=rollout"
  "file_4x3_bound|--domain=pomdp_file --params=path=$models/4x3.95.pomdp --leaf_value=belief_bound --algorithm=pomcp --max_steps=30 --sims_per_step=1000 --episodes=2"
  "corridor_bound_pomcpe|--domain=pomdp_file --params=path=$models/corridors/corridor-L6-p0.9.pomdp --leaf_value=belief_bound --max_steps=40 --sims_per_step=1000 --episodes=2"
  "tiger_bound_threads|--domain=tiger --leaf_value=belief_bound --algorithm=pomcp --max_steps=30 --sims_per_step=1000 --episodes=2 --search_threads=2"
  "hallway_default|--params=k1=2,k2=2 --sims_per_step=2000 --episodes=3"
  "file_paint_default|--domain=pomdp_file --params=path=$models/paint.95.pomdp --max_steps=30 --sims_per_step=1000 --episodes=2"
  "tag_plugin|--domain_plugins=$plugins/tag/tag.so --domain=tag --max_steps=60 --sims_per_step=2000 --episodes=4 --leaf_value=rollout"
  "laser_tag_plugin|--domain_plugins=$plugins/laser_tag/laser_tag.so --domain=laser_tag --max_steps=30 --sims_per_step=500 --episodes=2 --leaf_value=rollout"
)

out=$(mktemp)
trap 'rm -f "$out"' EXIT
for entry in "${configs[@]}"; do
  name=${entry%%|*}
  # shellcheck disable=SC2086  # the arguments are words
  "$bin/pomcpe-experiment" ${entry#*|} --threads=1 --json |
    /usr/bin/python3 -c '
import json, sys
name = sys.argv[1]
for line in sys.stdin:
    r = json.loads(line)
    fields = ("mean_discounted", "mean_cumulative", "mean_steps", "success_rate",
              "model_steps_per_sim", "advance_failures")
    print(name, *("%s=%.17g" % (f, r[f]) for f in fields), sep="\t")
' "$name" >>"$out"
done

if [ "$update" = --update ]; then
  cp "$out" "$golden"
  echo "wrote $golden ($(wc -l <"$golden") configurations)"
  exit 0
fi
[ -f "$golden" ] || { echo "FAIL: no $golden (run with --update)"; exit 1; }
if ! diff -u "$golden" "$out"; then
  echo "FAIL: results at a simulation budget differ from $golden (above: - recorded, + now)"
  exit 1
fi
echo "PASS: $(wc -l <"$out") configurations bit-identical to $golden"
