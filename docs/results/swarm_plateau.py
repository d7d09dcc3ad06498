#!/usr/bin/env python3
"""When do isolated robots plateau? Reads a swarmsim --seeds folder of
scenarios/swarm_exchange.xml with exchange off and applies the run-length rule
of docs/results/swarm.md ("Run length"):

  m(t)    the swarm's mean fitness of the evaluations ending in [t - W, t),
          averaged over the seeds; W = 10 % of the measured length;
  c(b)    the same for the 60 s bins [b, b + 60) (the plot's curve);
  rise(t) the least-squares slope of c over the bins from t to the end,
          times W, relative to m(t): how much the rest of the run rises per
          further 10 % of the run (a fit over the rest, so one noisy window
          does not decide);
  plateau the earliest t (a multiple of 60 s, W <= t <= 0.75 x the length,
          so the fit has a quarter of the run) with rise(t) < RISE (2 %).

Prints the window means at every 10 % of the run, rise() there and the
plateau time, and writes the same lines between the page's plateau markers.

    swarm_plateau.py OFF [PAGE.md] [--until S] [--block NAME]

OFF: a folder or the stored runs (data/swarm.csv.gz:off, swarm_store.py);
--until S: the first S simulated seconds of every run (the run of length S);
--block NAME: the page's markers "<!-- NAME: docs/results/swarm_plateau.py -->"
and "<!-- end of NAME -->" (default plateau).
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from swarm_summary import duration, fail, fmt, read_condition, require_length, write_between  # noqa: E402

WINDOW = 0.10  # of the measured length
STEP = 60.0  # s, the grid of window ends
RISE = 0.02  # a rise below 2 % per further 10 % of the run is level


def seed_list(runs):
    """The seeds as "1-30" where they are consecutive integers, else listed."""
    seeds = list(runs)
    try:
        numbers = sorted(int(s) for s in seeds)
    except ValueError:
        return ", ".join(str(s) for s in seeds)
    if len(numbers) > 2 and numbers == list(range(numbers[0], numbers[-1] + 1)):
        return f"{numbers[0]}-{numbers[-1]}"
    return ", ".join(str(n) for n in numbers)


def timelines(runs):
    """Per run: its evaluations' end times, sorted, and the running sums of
    their fitness, so that a window's mean is two binary searches."""
    out = []
    for run in runs.values():
        pairs = sorted((t, f) for evals in run.values() for t, f in evals)
        t = np.array([p[0] for p in pairs])
        sums = np.concatenate(([0.0], np.cumsum([p[1] for p in pairs])))
        out.append((t, sums))
    return out


def window_mean(lines, lo, hi):
    """Mean over runs of the swarm's mean fitness of the evaluations ending in [lo, hi)."""
    means = []
    for t, sums in lines:
        i, j = np.searchsorted(t, lo, "left"), np.searchsorted(t, hi, "left")
        if j > i:
            means.append((sums[j] - sums[i]) / (j - i))
    return float(np.mean(means))


def rise(lines, t, w, end):
    """Least-squares slope of the 60 s bin curve over [t, end), times w, over m(t)."""
    starts = np.arange(t, end - 1e-9, STEP)
    c = np.array([window_mean(lines, b, b + STEP) for b in starts])
    slope = np.polyfit(starts + STEP / 2, c, 1)[0]
    return slope * w / window_mean(lines, t - w, t)


def plateau_time(lines, end):
    """The rule's plateau time of runs of length `end` (timelines()), or None."""
    w = WINDOW * end
    grid = np.arange(w, 0.75 * end + 1e-9, STEP)
    return next((t for t in grid if rise(lines, t, w, end) < RISE), None)


def candidate_lengths(a, lengths):
    """One line per candidate length L: the rule on the first L s of every run."""
    runs = read_condition(a.off)
    lines = [
        f"Isolated runs: {len(runs)} seeds ({seed_list(runs)}), {fmt(duration(runs), 0)} simulated s each, "
        "read at each length L (the first L s of every run):",
        "",
        "| length L (s) | plateau by the rule |",
        "|---|---|",
    ]
    lines_of_runs = timelines(runs)
    for length in lengths:
        require_length(runs, length, a.off)
        # Only evaluations ending before `length` are read: the run of that length.
        t = plateau_time(lines_of_runs, length)
        lines.append(f"| {fmt(length, 0)} | {'none' if t is None else 'from ' + fmt(t, 0) + ' s'} |")
    return lines


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("off")
    p.add_argument("page", nargs="?")
    p.add_argument("--until", type=float)
    p.add_argument("--block", default="plateau")
    p.add_argument("--lengths", help="comma-separated lengths L: only the rule's answer for each")
    a = p.parse_args()
    if a.until is not None and not (math.isfinite(a.until) and a.until > 0):
        fail(f"--until must be a positive number of seconds, got {a.until:g}")
    if a.lengths is not None:
        try:
            lengths = [float(x) for x in a.lengths.split(",")]
        except ValueError:
            fail(f"--lengths: expected comma-separated seconds, got {a.lengths!r}")
        if not all(math.isfinite(x) and x > 0 for x in lengths):
            fail(f"--lengths: every length must be a positive number of seconds, got {a.lengths!r}")
        lines = candidate_lengths(a, lengths)
    else:
        lines = rule_table(a)
    print("\n".join(lines))
    if a.page is not None:
        write_between(a.page, f"<!-- {a.block}: docs/results/swarm_plateau.py -->", f"<!-- end of {a.block} -->", lines)


def rule_table(a):
    """The window means at every 10 % of the run, rise() there and the plateau time."""
    runs = read_condition(a.off, a.until)
    end = duration(runs)
    w = WINDOW * end
    lines_of_runs = timelines(runs)
    plateau = plateau_time(lines_of_runs, end)
    tenths = [w * k for k in range(1, int(round(1 / WINDOW)) + 1)]
    lines = [
        f"Isolated runs: {len(runs)} seeds ({seed_list(runs)}), {fmt(end, 0)} simulated s each; "
        f"window W = {fmt(w, 0)} s (10 % of the run).",
        "",
        "| window ends at (s) | " + " | ".join(fmt(t, 0) for t in tenths) + " |",
        "|---" * (len(tenths) + 1) + "|",
        "| swarm mean fitness in the window | " + " | ".join(fmt(window_mean(lines_of_runs, t - w, t)) for t in tenths) + " |",
        "| rise of the rest per further 10 % (fit) | "
        + " | ".join(f"{100 * rise(lines_of_runs, t, w, end):+.1f} %" if t <= 0.75 * end + 1e-9 else "-" for t in tenths)
        + " |",
        "",
        (
            f"Plateau (the rest of the run rises less than {100 * RISE:.0f} % per further 10 %): "
            f"from {fmt(plateau, 0)} s."
            if plateau is not None
            else f"No plateau within {fmt(end, 0)} s: up to {fmt(0.75 * end, 0)} s the rest of the run still rises "
            f"by {100 * RISE:.0f} % or more per further 10 %."
        ),
    ]
    return lines


if __name__ == "__main__":
    main()
