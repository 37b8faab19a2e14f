"""Tables and figures of the project's results.

One package for everything the scripts print or draw from results
(`pomcpe-experiment --json`, `pomcpe-bench` and `pomcpe-load` output,
`docs/results/`): the scripts under scripts/ call its modules with
`/usr/bin/python3 -m pomcpe_results.MODULE`, and tests/results_test.py
checks them on rows of known value.

  read          the readers every module shares: JSON lines, reference values
  experiments   pomcpe-experiment lines as a Markdown table (scripts/results-table)
  files         the .pomdp experiments beside SARSOP (scripts/pomdp-files-table)
  before_after  every model before and after the belief bound (scripts/before-after)
  bench         two pomcpe-bench builds, interleaved (scripts/bench-compare)
  plot          the PNG figures (scripts/plot)
"""
