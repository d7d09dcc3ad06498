#!/usr/bin/env python3
"""Summarises an `annevo experiment --json` file by the values of one column:
for each value, the runs solved and the range of our mean / thesis mean over
the rows with that value (rows without a solved run or a thesis mean are left
out of the range), as a Markdown table.
    docs/results/by_column.py RESULTS.json COLUMN"""
import json
import sys

doc = json.load(open(sys.argv[1]))
column = sys.argv[2]
if column not in doc["columns"]:
    sys.exit(f"{sys.argv[1]}: no column '{column}'; expected one of {', '.join(doc['columns'])}")
groups = {}
for row in doc["rows"]:
    g = groups.setdefault(row["columns"][column], {"rows": 0, "solved": 0, "runs": 0, "ratios": []})
    g["rows"] += 1
    g["solved"] += row["summary"]["solved"]
    g["runs"] += row["summary"]["runs"]
    if row["mean_ratio"] is not None:
        g["ratios"].append(row["mean_ratio"])
print(f"| {column} | rows | solved | mean / thesis mean, range over the rows |")
print("| --- | ---: | ---: | --- |")
total = [0, 0]
for value, g in groups.items():
    r = g["ratios"]
    text = f"{min(r):.1f}x-{max(r):.1f}x" if r else "-"
    print(f"| {value} | {g['rows']} | {g['solved']}/{g['runs']} | {text} |")
    total[0] += g["solved"]
    total[1] += g["runs"]
print(f"\n{total[0]} of {total[1]} runs solved.")
