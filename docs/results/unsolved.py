#!/usr/bin/env python3
"""Prints, for every row of an `annevo experiment --json` file, the best
fitness (steps balanced) of each unsolved run, as a Markdown table.
    docs/results/unsolved.py RESULTS.json"""
import json
import sys

doc = json.load(open(sys.argv[1]))
cols = doc["columns"]
print("| " + " | ".join(cols) + " | unsolved | best fitness of the unsolved runs |")
print("|" + " --- |" * (len(cols) + 2))
for row in doc["rows"]:
    best = sorted(r["best_fitness"] for r in row["runs"] if not r["solved"])
    text = ", ".join(f"{b:g}" for b in best) if best else "-"
    print("| " + " | ".join(str(row["columns"][c]) for c in cols) + f" | {len(best)}/{len(row['runs'])} | {text} |")
