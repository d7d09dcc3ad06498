#!/usr/bin/env python3
"""The tables of docs/results/efficiency.md from `annevo experiment --json`
files: per row the setting, solved/runs, mean, median and max evaluations to
solve (solved runs), the mean generalization score of the winners, the
published mean and our mean divided by it, and the CPU seconds per solved run
(all runs' CPU time over the solved runs; the JSON's "timing").
    docs/results/efficiency.py RESULTS.json [RESULTS.json ...]"""
import json
import sys


def setting(row):
    cols = row["columns"]
    parts = [cols.get("algorithm", row["setting"]["algorithm"])]
    for key, value in cols.items():
        if key != "algorithm" and value not in ("-", "default"):
            parts.append(f"{key} {value}")
    return ", ".join(parts)


def number(v, digits=0):
    if v is None:
        return "-"
    return f"{v:,.{digits}f}"


for path in sys.argv[1:]:
    doc = json.load(open(path))
    print(f"{doc['title']} (`{doc['file']}`)\n")
    print("| setting | solved | mean | median | max | generalization | published mean | mean / published | CPU s per solved run |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for row in doc["rows"]:
        s = row["summary"]
        gen = s.get("generalization", {}).get("mean")
        ref = row["reference"].get("mean")
        ratio = row["mean_ratio"]
        cpu = row.get("timing", {}).get("cpu_seconds_per_solved")
        print(f"| {setting(row)} | {s['solved']}/{s['runs']} | {number(s['mean'])} | {number(s['median'])} "
              f"| {number(s['max'])} | {number(gen)} | {number(ref)} | "
              f"{'-' if ratio is None else f'{ratio:.2f}'} | {number(cpu, 2)} |")
    print()
