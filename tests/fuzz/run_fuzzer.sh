#!/usr/bin/env bash
# run_fuzzer.sh FUZZER RUNS DICT|- SEED_DIR...: runs FUZZER for RUNS inputs,
# starting from the seed directories (read only: new inputs go to a scratch
# directory that is removed), and fails on the first crash or sanitizer report.
set -euo pipefail
fuzzer=$1 runs=$2 dict=$3
shift 3
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
seeds=()
for d in "$@"; do [ -d "$d" ] && seeds+=("$d"); done
args=(-runs="$runs" -max_len=65536 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1)
[ "$dict" != - ] && args+=(-dict="$dict")
"$fuzzer" "${args[@]}" "$scratch" "${seeds[@]}"
