#!/usr/bin/env python3
"""Summarises the runs of simulation_runs.sh: per scenario and algorithm, the
best evaluation fitness (mean, sd, min, max over seeds), the re-evaluated best
network (simulation_reevaluate.sh), the mean fitness of the last 10
evaluations, and the random baseline = the first 10 evaluations of
random-search (random networks): their best and their mean.
    simulation_summary.py OUT_DIR [--online DIR]      the tables of the runs
    simulation_summary.py OUT_DIR [--online DIR] --store FILE.csv
                                                      also keep every run's figures
    simulation_summary.py --from FILE.csv             the tables of stored runs
    simulation_summary.py OUT_DIR [--online DIR] --check-prefix FILE.csv
                                                      the runs (a shorter re-run of
                                                      the same seeds) begin with the
                                                      stored runs' first evaluations
--online DIR: the GNARL runs of DIR (simulation_runs.sh with GNARL_PARAMS, the
online settings) as extra rows "ALG, online settings¹".
--swarm: OUT_DIR holds the runs of simulation_swarm.sh instead (one folder per
seed, one log per robot): a table line per seed and robot."""
import argparse, csv, statistics, sys
from pathlib import Path

SCENARIOS = ["food_gathering", "wall_following", "obstacle_avoidance"]
ALGS = ["gnarl-classic", "gnarl-island", "eant", "neat", "one-neat", "random-search"]
ONLINE = ", online settings¹"
FIRST = 10  # evaluations kept per run: the random baseline and the prefix check
FIELDS = ["scenario", "algorithm", "seed", "evaluations", "best", "last10_mean", "first", "reevaluations"]


def evolution_fitness(log):
    """The fitness texts of a run's evolution evaluations, in order."""
    with open(log, newline="") as f:
        return [r["fitness"] for r in csv.DictReader(f) if r["phase"] == "evolution"]


def collect(out, algs, suffix):
    """Every run of OUT_DIR as a record of the figures the tables need."""
    records = []
    for scen in SCENARIOS:
        for alg in algs:
            for run in sorted((out / scen / alg).glob("*")):
                files = list(run.glob("*/evaluations.csv"))
                if not files:
                    continue
                texts = evolution_fitness(files[0])
                if not texts:
                    continue
                f = [float(t) for t in texts]
                re = list(run.glob("reevaluation/*/evaluations.csv"))
                reevals = []
                if re:
                    with open(re[0], newline="") as fh:
                        reevals = [r["fitness"] for r in csv.DictReader(fh)]
                records.append({"scenario": scen, "algorithm": alg + suffix, "seed": run.name,
                                "evaluations": str(len(f)), "best": repr(max(f)),
                                "last10_mean": repr(statistics.mean(f[-10:])),
                                "first": " ".join(texts[:FIRST]), "reevaluations": " ".join(reevals)})
    return records


def collect_swarm(out, least=20):
    """Every robot of every seed of simulation_swarm.sh's OUT_DIR (with at
    least `least` evaluations) as a record."""
    records = []
    for run in sorted(out.iterdir(), key=lambda p: p.name):
        for log in sorted(run.glob("forager*/evaluations.csv")):
            texts = evolution_fitness(log)
            if len(texts) < max(least, 1):
                continue
            f = [float(t) for t in texts]
            records.append({"scenario": "swarm_food_gathering", "algorithm": log.parent.name, "seed": run.name,
                            "evaluations": str(len(f)), "best": repr(max(f)),
                            "last10_mean": repr(statistics.mean(f[-10:])),
                            "first": " ".join(texts[:FIRST]), "reevaluations": ""})
    return records


def print_swarm(records):
    print("| seed | robot | evaluations | first 10: mean | last 10: mean | best evaluation |")
    print("|---|---|---:|---:|---:|---:|")
    firsts, lasts = [], []
    for r in records:
        firsts.append(statistics.mean(float(t) for t in r["first"].split()))
        lasts.append(float(r["last10_mean"]))
        print(f"| {r['seed']} | {r['algorithm']} | {r['evaluations']} | {firsts[-1]:.3f} | {lasts[-1]:.3f} | {float(r['best']):.3f} |")
    if firsts:
        print(f"\nAll robots: first 10 evaluations {statistics.mean(firsts):.3f} ± {sd(firsts):.3f}, "
              f"last 10 {statistics.mean(lasts):.3f} ± {sd(lasts):.3f}; last > first for "
              f"{sum(l > f for f, l in zip(firsts, lasts))} of {len(firsts)} robots")


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def sd(v):
    return statistics.stdev(v) if len(v) > 1 else 0.0


def fmt(v):
    if not v:
        return "—"
    return f"{statistics.mean(v):.3f} ± {sd(v):.3f} [{min(v):.3f}, {max(v):.3f}]"


def print_tables(records):
    order = ALGS + [a + ONLINE for a in ALGS]
    for scen in SCENARIOS:
        print(f"\n### {scen}\n")
        print("| algorithm | runs | evaluations/run | best evaluation: mean ± sd [min, max] | best network re-evaluated (3 evaluations): mean ± sd [min, max] | last 10 evaluations: mean ± sd |")
        print("|---|---|---|---|---|---|")
        base_best, base_mean = [], []
        for alg in order:
            runs = [r for r in records if r["scenario"] == scen and r["algorithm"] == alg]
            if not runs:
                continue
            bests = [float(r["best"]) for r in runs]
            lasts = [float(r["last10_mean"]) for r in runs]
            n_eval = [int(r["evaluations"]) for r in runs]
            reevals = [statistics.mean(float(t) for t in r["reevaluations"].split())
                       for r in runs if r["reevaluations"].split()]
            if alg == "random-search":
                for r in runs:
                    first = [float(t) for t in r["first"].split()]
                    base_best.append(max(first))
                    base_mean.append(statistics.mean(first))
            print(f"| {alg} | {len(bests)} | {statistics.mean(n_eval):.0f} | {statistics.mean(bests):.3f} ± {sd(bests):.3f} "
                  f"[{min(bests):.3f}, {max(bests):.3f}] | {fmt(reevals)} | {statistics.mean(lasts):.3f} ± {sd(lasts):.3f} |")
        if base_best:
            print(f"| *random networks* (random-search, first 10 evaluations) | {len(base_best)} | 10 | "
                  f"{statistics.mean(base_best):.3f} ± {sd(base_best):.3f} [{min(base_best):.3f}, {max(base_best):.3f}] | "
                  f"— | {statistics.mean(base_mean):.3f} ± {sd(base_mean):.3f} (mean of the 10) |")


def check_prefix(records, stored_path):
    """Every run that is stored begins with the stored run's first
    evaluations (text for text); runs not stored are left out."""
    stored = {(r["scenario"], r["algorithm"], r["seed"]): r["first"].split() for r in load(stored_path)}
    bad, runs, compared = 0, 0, 0
    for r in records:
        key = (r["scenario"], r["algorithm"], r["seed"])
        if key not in stored:
            continue
        runs += 1
        now, was = r["first"].split(), stored[key]
        n = min(len(now), len(was))
        compared += n
        if n == 0 or now[:n] != was[:n]:
            print(f"{'/'.join(key)}: first evaluations {now[:n]} differ from the stored {was[:n]} ({stored_path})",
                  file=sys.stderr)
            bad += 1
    if runs == 0:
        print(f"none of the runs is stored in {stored_path}", file=sys.stderr)
        bad += 1
    if bad:
        sys.exit(1)
    print(f"{runs} runs begin with the stored runs' evaluations ({compared} evaluations compared, {stored_path.name})")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("out", nargs="?", type=Path, help="OUT_DIR of simulation_runs.sh")
    p.add_argument("--online", type=Path, help="OUT_DIR of the GNARL runs with the online settings")
    p.add_argument("--store", type=Path, help="write every run's figures to this CSV file")
    p.add_argument("--from", dest="stored", type=Path, help="print the tables of a CSV file written by --store")
    p.add_argument("--swarm", action="store_true", help="the runs (or stored runs) are simulation_swarm.sh's")
    p.add_argument("--check-prefix", type=Path, help="compare the runs' first evaluations with this stored CSV file")
    a = p.parse_args()
    if (a.out is None) == (a.stored is None):
        p.error("give either OUT_DIR or --from FILE")
    show = print_swarm if a.swarm else print_tables
    if a.stored is not None:
        show(load(a.stored))
        return
    # A prefix may be shorter than the 20 evaluations a summary needs.
    least = 1 if a.check_prefix is not None else 20
    records = collect_swarm(a.out, least) if a.swarm else collect(a.out, ALGS, "")
    if a.online is not None:
        records += collect(a.online, ["gnarl-classic", "gnarl-island"], ONLINE)
    if a.check_prefix is not None:
        check_prefix(records, a.check_prefix)
        return
    if a.store is not None:
        tmp = a.store.with_name(a.store.name + ".tmp")
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS, lineterminator="\n")
            w.writeheader()
            w.writerows(records)
        tmp.replace(a.store)
    show(records)


main()
