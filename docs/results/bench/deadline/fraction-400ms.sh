#!/usr/bin/env bash
# The cap on --deadline_margin as a fraction of the time left, beside two CPU
# hogs: needs a server built with fraction-env.patch (POMCPE_MARGIN_FRACTION).
set -u
bin=${BIN:-build/bin}  # a build with fraction-env.patch applied
out=${OUT:-fraction-400ms.jsonl}; : > $out
yes >/dev/null & h1=$!; yes >/dev/null & h2=$!
for round in 1 2 3; do
  for margin in 10 20; do
    POMCPE_MARGIN_FRACTION=5 $bin/pomcpe-server --address=127.0.0.1:0 --state_dir=$(mktemp -d)/state --deadline_margin=${margin}ms > /tmp/pomcpe-fraction.out 2>/tmp/pomcpe-fraction.err &
    pid=$!
    for _ in $(seq 100); do [ -s /tmp/pomcpe-fraction.out ] && break; sleep 0.05; done
    addr=$(head -n1 /tmp/pomcpe-fraction.out | sed -n 's/^listening on //p')
    ($bin/pomcpe-load --server=$addr --sessions=8 --rounds=15 --budget_ms=2000 --deadline_ms=400 --overhead_samples=0 --json 2>/dev/null || true) | sed "s/}\$/, \"margin\": $margin, \"round\": $round}/" >> $out
    kill -TERM $pid; wait $pid
  done
done
kill $h1 $h2
