#!/usr/bin/env python3
"""Estimated efficiency of `annevo experiment` over P MPI ranks (docs/cluster.md).

    bench/mpi/efficiency.py RESULT.json --seconds-per-evaluation S --dispatch-us D [--ranks 2 64 256]

RESULT.json is an `annevo experiment --json` output (e.g. docs/results/data/table_6_3.json).
Each run's length is its CPU seconds where the file records them ("timing"), else its
evaluations times S. The runs are scheduled as RunDispatcher does: in row order, one at
a time to whichever rank is free first (rank 0 computes too, so P ranks are P slots), and
every run on a worker rank costs D microseconds more (the dispatch bench_mpi_dispatch
measures). Efficiency = (sum of the runs' lengths) / (P x the time the last run ends);
speed-up = P x efficiency. It leaves out what no scheduling can change (reading the files
on every rank, rank 0 writing the JSON after every row).
"""
import argparse
import heapq
import json
import sys


def run_lengths(doc, seconds_per_evaluation):
    lengths = []
    for row in doc["rows"]:
        cpu = row.get("timing", {}).get("cpu_seconds")
        for k, run in enumerate(row["runs"]):
            if cpu and k < len(cpu):
                lengths.append(float(cpu[k]))
            elif seconds_per_evaluation is not None:
                lengths.append(run["evaluations"] * seconds_per_evaluation)
            else:
                sys.exit("the file records no CPU seconds: give --seconds-per-evaluation")
    return lengths


def makespan(lengths, ranks, dispatch):
    free = [(0.0, r) for r in range(ranks)]  # (time the rank is free, rank)
    heapq.heapify(free)
    end = 0.0
    for t in lengths:
        at, rank = heapq.heappop(free)
        done = at + t + (dispatch if rank > 0 else 0.0)
        end = max(end, done)
        heapq.heappush(free, (done, rank))
    return end


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("result")
    ap.add_argument("--seconds-per-evaluation", type=float)
    ap.add_argument("--dispatch-us", type=float, required=True)
    ap.add_argument("--ranks", type=int, nargs="+", default=[2, 64, 256])
    a = ap.parse_args()
    with open(a.result) as f:
        doc = json.load(f)
    lengths = run_lengths(doc, a.seconds_per_evaluation)
    work = sum(lengths)
    print(f"{len(lengths)} runs, {work:.1f} s of work, longest run {max(lengths):.2f} s, "
          f"dispatch {a.dispatch_us:g} us per run")
    print("| ranks | time | speed-up | efficiency |")
    print("| ---: | ---: | ---: | ---: |")
    for p in a.ranks:
        span = makespan(lengths, p, a.dispatch_us * 1e-6)
        print(f"| {p} | {span:.1f} s | {work / span:.1f} | {100 * work / (p * span):.0f}% |")


if __name__ == "__main__":
    main()
