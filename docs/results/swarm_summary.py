#!/usr/bin/env python3
"""Summarises the swarm comparison (scripts/swarm_comparison.sh): exchange on
vs off, one swarmsim --seeds folder each, or the stored runs
(data/swarm.csv.gz:NAME, swarm_store.py). Per run: the swarm's mean fitness
over the last quarter of the run and the fraction of robots whose own mean
there is above twice the random-network level; a Mann-Whitney U test of the
two conditions (two-sided p, rank-biserial correlation); a plot of the swarm's
mean fitness over time with a band. Writes the numbers between the markers of
the results page and the plot beside it.

    swarm_summary.py ON OFF PAGE.md [PLOT.png] [--until S] [--block NAME]
                     [--on LABEL] [--off LABEL] [--random COND]

ON, OFF: the two conditions (a folder or FILE.csv.gz:NAME); --until S: only
the first S simulated seconds of every run (a run depends only on its
scenario and seed, not on its length, so this is the run of length S);
--block NAME: the markers "<!-- NAME: docs/results/swarm_summary.py -->" and
"<!-- end of NAME -->" (default numbers); --random COND: the isolated runs
whose first evaluations give the random-network level (default OFF).
"""
import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.stats import mannwhitneyu  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import swarm_store  # noqa: E402

BIN = 60.0  # s, the plot's time bins
POPULATION = 10  # the first POPULATION evaluations of a robot are its random initial networks


def fail(msg):
    sys.exit("swarm_summary.py: " + msg)


def read_condition(spec, until=None):
    """{seed: {robot: [(end time, fitness), ...]}} of the evolution phase."""
    return {seed: robots for seed, (robots, _) in read_with_migrations(spec, until).items()}


def read_with_migrations(spec, until=None):
    """{seed: (robots, migrations)} (swarm_store.load), cut at `until` s if given."""
    runs = swarm_store.condition(spec)
    if until is None:
        return runs
    require_length({seed: robots for seed, (robots, _) in runs.items()}, until, spec)
    out = {}
    for seed, (robots, migrations) in runs.items():
        out[seed] = (
            {r: [(t, f) for t, f in evals if t <= until] for r, evals in robots.items()},
            None if migrations is None else {r: [(t, k) for t, k in m if t <= until] for r, m in migrations.items()},
        )
    return out


def require_length(runs, length, spec):
    """Fails unless every run ({seed: robots}) lasts at least `length` s."""
    for seed, robots in runs.items():
        if max(t for evals in robots.values() for t, _ in evals) < length:
            fail(f"{spec}: seed {seed} ends before {length:g} s")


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
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("on")
    p.add_argument("off")
    p.add_argument("page")
    p.add_argument("plot", nargs="?")
    p.add_argument("--until", type=float)
    p.add_argument("--block", default="numbers")
    p.add_argument("--on", dest="on_label", default="exchange on")
    p.add_argument("--off", dest="off_label", default="exchange off")
    p.add_argument("--random", help="the isolated runs of the random-network level (default OFF)")
    a = p.parse_args()
    if a.until is not None and not (math.isfinite(a.until) and a.until > 0):
        fail(f"--until must be a positive number of seconds, got {a.until:g}")
    on_runs = read_with_migrations(a.on, a.until)
    on = {seed: robots for seed, (robots, _) in on_runs.items()}
    off = read_condition(a.off, a.until)
    isolated = off if a.random is None else read_condition(a.random, a.until)
    end = max(duration(on), duration(off))
    # The random-network level: the isolated robots' first POPULATION
    # evaluations (GNARL's random initial population, before any selection).
    first = [f for run in isolated.values() for evals in run.values() for _, f in evals[:POPULATION]]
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
    migrations = [
        (sum(len(m) for m in ms.values()), sum(k for m in ms.values() for _, k in m))
        for _, ms in on_runs.values()
        if ms is not None
    ]
    if a.plot is not None:
        plot(a, on, off, end, random_level, threshold)

    def row(name, a):
        return f"| {name} | {fmt(np.mean(a))} | {fmt(np.median(a))} | {fmt(np.min(a))} | {fmt(np.max(a))} |"

    lines = [
        f"Runs: {len(on)} {a.on_label}, {len(off)} {a.off_label}; {fmt(end, 0)} simulated s each; last quarter = "
        f"evaluations ending after {fmt(0.75 * end, 0)} s.",
        f"Random-network level (the isolated robots' first {POPULATION} evaluations, "
        f"{len(first)} in all): {fmt(random_level, 4)}; twice that: {fmt(threshold, 4)}.",
        "",
        "| per run | mean | median | min | max |",
        "|---|---|---|---|---|",
        row(f"swarm mean fitness, last quarter, {a.on_label}", on_mean),
        row(f"swarm mean fitness, last quarter, {a.off_label}", off_mean),
        row(f"fraction of robots above 2 x random, {a.on_label}", on_frac),
        row(f"fraction of robots above 2 x random, {a.off_label}", off_frac),
        row(f"swarm mean fitness, first quarter, {a.on_label}", on_early),
        row(f"swarm mean fitness, first quarter, {a.off_label}", off_early),
        "",
        f"| Mann-Whitney U, {a.on_label} vs {a.off_label} (two-sided) | U | p | rank-biserial r (first > second: +) |",
        "|---|---|---|---|",
        f"| swarm mean fitness, last quarter | {fmt(u_mean, 1)} | {p_mean:.3g} | {fmt(r_mean, 2)} |",
        f"| fraction above 2 x random | {fmt(u_frac, 1)} | {p_frac:.3g} | {fmt(r_frac, 2)} |",
        f"| swarm mean fitness, first quarter (not the goal's measure) | {fmt(u_early, 1)} | {p_early:.3g} | "
        f"{fmt(r_early, 2)} |",
    ]
    if migrations:
        lines += [
            "",
            f"Networks heard per run ({a.on_label}): mean {fmt(np.mean([m[0] for m in migrations]), 0)}, "
            f"taken {fmt(np.mean([m[1] for m in migrations]), 0)} (migrations.csv), i.e. "
            f"{fmt(np.mean([m[1] for m in migrations]) / evaluations_per_run(on), 2)} migrants taken per evaluation.",
        ]
    write_between(
        a.page, f"<!-- {a.block}: docs/results/swarm_summary.py -->", f"<!-- end of {a.block} -->", lines
    )
    print("\n".join(lines))


def plot(a, on, off, end, random_level, threshold):
    """Mean over runs of the swarm's mean per bin, band = 25-75 % of runs."""
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
    for label, runs, color in ((a.on_label, on, "tab:blue"), (a.off_label, off, "tab:orange")):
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
    fig.savefig(a.plot)


if __name__ == "__main__":
    main()
