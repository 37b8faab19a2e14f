"""The readers every table and figure shares."""

import json
import os
import sys


def jsonl(path, missing_ok=False):
    """The JSON objects of a file of JSON lines ("-": standard input), blank
    lines skipped. A missing file is an error, or [] with missing_ok."""
    if path == "-":
        return [json.loads(l) for l in sys.stdin if l.strip()]
    if missing_ok and not os.path.exists(path):
        return []
    with open(path) as f:
        return [json.loads(l) for l in f if l.strip()]


def reference_values(path="models/reference-values.tsv"):
    """models/reference-values.tsv by file name: its tab-separated fields
    (file, states, actions, observations, discount, ..., SARSOP lower at 6,
    upper at 7, ...), comment lines skipped."""
    out = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            fields = line.rstrip("\n").split("\t")
            out[fields[0]] = fields
    return out
