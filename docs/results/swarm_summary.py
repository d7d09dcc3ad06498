#!/usr/bin/env python3
"""Summarises the swarm comparison (scripts/swarm_comparison.sh): exchange on
vs off, one swarmsim --seeds folder each. Per run: the swarm's mean fitness
over the last quarter of the run and the fraction of robots whose own mean
there is above twice the random-network level; a Mann-Whitney U test of the
two conditions (two-sided p, rank-biserial correlation); a plot of the swarm's
mean fitness over time with a band. Writes the numbers between the markers of
the results page and the plot beside it.

    swarm_summary.py ON_DIR OFF_DIR PAGE.md PLOT.png
"""
import csv
import glob
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.stats import mannwhitneyu  # noqa: E402

BIN = 60.0  # s, the plot's time bins
POPULATION = 10  # the first POPULATION evaluations of a robot are its random initial networks


def fail(msg):
    sys.exit("swarm_summary.py: " + msg)


def read_run(seed_dir):
    """{robot: [(end time, fitness), ...]} of the evolution phase."""
    robots = {}
    for path in sorted(glob.glob(os.path.join(seed_dir, "*", "evaluations.csv"))):
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        if not rows:
            fail(f"{path}: no evaluations")
        robots[rows[0]["robot"]] = [(float(r["time"]), float(r["fitness"])) for r in rows if r["phase"] == "evolution"]
    if not robots:
        fail(f"{seed_dir}: no */evaluations.csv")
    return robots


def read_condition(folder):
    runs = {}
    for d in glob.glob(os.path.join(folder, "seed-*")):
        m = re.fullmatch(r"seed-(\d+)", os.path.basename(d))
        if m:
            runs[int(m.group(1))] = read_run(d)
    if not runs:
        fail(f"{folder}: no seed-K folders")
    return dict(sorted(runs.items()))


def duration(runs):
    return max(t for run in runs.values() for evals in run.values() for t, _ in evals)


def last_quarter(run, end):
    """The swarm's mean over the last quarter and each robot's own mean there."""
    per_robot = {}
    for robot, evals in run.items():
        xs = [f for t, f in evals if t > 0.75 * end]
        if xs:
            per_robot[robot] = sum(xs) / len(xs)
    if not per_robot:
        fail(f"a run without evaluations after {0.75 * end:g} s (unfinished?)")
    return sum(per_robot.values()) / len(per_robot), per_robot


def first_quarter(run, end):
    """The swarm's mean over the first quarter."""
    xs = [f for evals in run.values() for t, f in evals if t <= 0.25 * end]
    return sum(xs) / len(xs)


def curve(run, end):
    """The swarm's mean fitness of the evaluations ending in each time bin."""
    bins = int(math.ceil(end / BIN))
    sums, counts = np.zeros(bins), np.zeros(bins)
    for evals in run.values():
        for t, f in evals:
            k = min(bins - 1, int(t // BIN))
            sums[k] += f
            counts[k] += 1
    with np.errstate(invalid="ignore"):
        return sums / counts


def evaluations_per_run(runs):
    return np.mean([sum(len(e) for e in run.values()) for run in runs.values()])


def rank_biserial(u, n1, n2):
    # r = 2U/(n1 n2) - 1 with U of the first sample: +1 when every first-sample
    # run beats every second-sample run (equal to Cliff's delta).
    return 2.0 * u / (n1 * n2) - 1.0


def fmt(x, digits=3):
    return f"{x:.{digits}f}"


def write_between(page, begin, stop, lines):
    """Replaces the text between the markers `begin` and `stop` of `page` by `lines`."""
    text = open(page).read()
    if begin not in text or stop not in text:
        fail(f"{page}: no '{begin}' ... '{stop}' markers")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(stop, 1)
    open(page, "w").write(head + begin + "\n" + "\n".join(lines) + "\n" + stop + tail)


def main():
    if len(sys.argv) != 5:
        fail("usage: swarm_summary.py ON_DIR OFF_DIR PAGE.md PLOT.png")
    on_dir, off_dir, page, plot = sys.argv[1:]
    on, off = read_condition(on_dir), read_condition(off_dir)
    end = max(duration(on), duration(off))
    # The random-network level: the isolated robots' first POPULATION
    # evaluations (GNARL's random initial population, before any selection).
    first = [f for run in off.values() for evals in run.values() for _, f in evals[:POPULATION]]
    random_level = sum(first) / len(first)
    threshold = 2.0 * random_level

    def per_run(runs):
        means, fractions = [], []
        for run in runs.values():
            mean, robots = last_quarter(run, end)
            means.append(mean)
            fractions.append(sum(1 for v in robots.values() if v > threshold) / len(robots))
        return np.array(means), np.array(fractions)

    on_mean, on_frac = per_run(on)
    off_mean, off_frac = per_run(off)
    on_early = np.array([first_quarter(run, end) for run in on.values()])
    off_early = np.array([first_quarter(run, end) for run in off.values()])
    u_early, p_early = mannwhitneyu(on_early, off_early, alternative="two-sided")
    r_early = rank_biserial(u_early, len(on_early), len(off_early))
    u_mean, p_mean = mannwhitneyu(on_mean, off_mean, alternative="two-sided")
    u_frac, p_frac = mannwhitneyu(on_frac, off_frac, alternative="two-sided")
    r_mean = rank_biserial(u_mean, len(on_mean), len(off_mean))
    r_frac = rank_biserial(u_frac, len(on_frac), len(off_frac))
    migrations = []
    for seed in on:
        path = os.path.join(on_dir, f"seed-{seed}", "migrations.csv")
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        migrations.append((len(rows), sum(int(r["taken"]) for r in rows)))

    # The plot: mean over runs of the swarm's mean per bin, band = 25-75 % of runs.
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
    for label, runs, color in (("exchange on", on, "tab:blue"), ("exchange off (isolated)", off, "tab:orange")):
        curves = np.array([curve(run, end) for run in runs.values()])
        t = (np.arange(curves.shape[1]) + 0.5) * BIN
        mean = np.nanmean(curves, axis=0)
        lo, hi = np.nanpercentile(curves, 25, axis=0), np.nanpercentile(curves, 75, axis=0)
        ax.plot(t, mean, color=color, label=f"{label}, mean of {len(runs)} runs")
        ax.fill_between(t, lo, hi, color=color, alpha=0.25, label=f"{label}, 25-75 % of runs")
    ax.axhline(random_level, color="grey", linestyle=":", label="random networks")
    ax.axhline(threshold, color="grey", linestyle="--", label="2 x random networks")
    ax.axvspan(0.75 * end, end, color="grey", alpha=0.08)
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel(f"swarm mean fitness per evaluation ({int(BIN)} s bins)")
    ax.set_title("scenarios/swarm_exchange.xml: 10 e-pucks, GNARL island, food gathering")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(plot)

    def row(name, a):
        return f"| {name} | {fmt(np.mean(a))} | {fmt(np.median(a))} | {fmt(np.min(a))} | {fmt(np.max(a))} |"

    lines = [
        f"Runs: {len(on)} with exchange, {len(off)} without; {fmt(end, 0)} simulated s each; last quarter = "
        f"evaluations ending after {fmt(0.75 * end, 0)} s.",
        f"Random-network level (the isolated robots' first {POPULATION} evaluations, "
        f"{len(first)} in all): {fmt(random_level, 4)}; twice that: {fmt(threshold, 4)}.",
        "",
        "| per run | mean | median | min | max |",
        "|---|---|---|---|---|",
        row("swarm mean fitness, last quarter, exchange on", on_mean),
        row("swarm mean fitness, last quarter, exchange off", off_mean),
        row("fraction of robots above 2 x random, exchange on", on_frac),
        row("fraction of robots above 2 x random, exchange off", off_frac),
        row("swarm mean fitness, first quarter, exchange on", on_early),
        row("swarm mean fitness, first quarter, exchange off", off_early),
        "",
        "| Mann-Whitney U, on vs off (two-sided) | U | p | rank-biserial r (on > off: +) |",
        "|---|---|---|---|",
        f"| swarm mean fitness, last quarter | {fmt(u_mean, 1)} | {p_mean:.3g} | {fmt(r_mean, 2)} |",
        f"| fraction above 2 x random | {fmt(u_frac, 1)} | {p_frac:.3g} | {fmt(r_frac, 2)} |",
        f"| swarm mean fitness, first quarter (not the goal's measure) | {fmt(u_early, 1)} | {p_early:.3g} | "
        f"{fmt(r_early, 2)} |",
        "",
        f"Networks heard per exchange run: mean {fmt(np.mean([m[0] for m in migrations]), 0)}, "
        f"taken {fmt(np.mean([m[1] for m in migrations]), 0)} (migrations.csv), i.e. "
        f"{fmt(np.mean([m[1] for m in migrations]) / evaluations_per_run(on), 2)} migrants taken per evaluation.",
    ]
    write_between(page, "<!-- numbers: docs/results/swarm_summary.py -->", "<!-- end of numbers -->", lines)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
