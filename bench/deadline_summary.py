#!/usr/bin/python3
"""Misses and p99 lateness by hogs, sessions and margin, from scripts/bench deadline's JSON lines.

  /usr/bin/python3 bench/deadline_summary.py docs/results/decisions/0007-deadline-margin/deadline.jsonl
"""
import collections
import json
import sys

for path in sys.argv[1:]:
    rows = [json.loads(line) for line in open(path)]
    agg = collections.defaultdict(lambda: [0, 0, []])
    for r in rows:
        key = (r['hogs'], r['sessions'], r['margin_ms'])
        agg[key][0] += r['deadline_missed']
        agg[key][1] += r['deadline_missed'] + r['plans']
        agg[key][2].append(r['lateness_p99_ms'])
    print(path)
    print('| hogs | sessions | --deadline_margin | missed | p99 of wall - deadline, ms (each round) |')
    print('|---|---|---|---|---|')
    for key in sorted(agg):
        missed, total, p99 = agg[key]
        print('| %d | %d | %d ms | %d / %d | %s |' % (key + (missed, total, ', '.join('%.2f' % x for x in p99))))
