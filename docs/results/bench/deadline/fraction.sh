#!/usr/bin/env bash
# The cap on --deadline_margin as a fraction of the time left, beside two CPU
# hogs: needs a server built with fraction-env.patch (POMCPE_MARGIN_FRACTION).
set -u
bin=${BIN:-build/bin}  # a build with fraction-env.patch applied
out=${OUT:-fraction.jsonl}; : > $out
yes >/dev/null & h1=$!; yes >/dev/null & h2=$!
for round in 1 2 3; do
  for frac in 10 5 3; do
    POMCPE_MARGIN_FRACTION=$frac $bin/pomcpe-server --address=127.0.0.1:0 --state_dir=$(mktemp -d)/state --deadline_margin=40ms > /tmp/pomcpe-fraction.out 2>/tmp/pomcpe-fraction.err &
    pid=$!
    for _ in $(seq 100); do [ -s /tmp/pomcpe-fraction.out ] && break; sleep 0.05; done
    addr=$(head -n1 /tmp/pomcpe-fraction.out | sed -n 's/^listening on //p')
    for sessions in 1 8; do
      ($bin/pomcpe-load --server=$addr --sessions=$sessions --rounds=30 --budget_ms=1000 --deadline_ms=100 --overhead_samples=0 --json 2>/dev/null || true) | sed "s/}\$/, \"fraction\": $frac, \"round\": $round}/" >> $out
    done
    kill -TERM $pid; wait $pid
  done
done
kill $h1 $h2
