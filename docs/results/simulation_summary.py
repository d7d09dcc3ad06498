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
    simulation_summary.py --shipped OUT_DIR|--from FILE.csv [--store FILE.csv]
                                                      the shipped scenarios' lines
    simulation_summary.py OUT_DIR [--online DIR] --check-prefix FILE.csv
                                                      the runs (a shorter re-run of
                                                      the same seeds) begin with the
                                                      stored runs' first evaluations
--online DIR: the GNARL runs of DIR (simulation_runs.sh with GNARL_PARAMS, the
online settings) as extra rows "ALG, online settings¹".
--swarm: OUT_DIR holds the runs of simulation_swarm.sh instead (one folder per
seed, one log per robot): a table line per seed and robot.
--shipped: OUT_DIR holds the runs of simulation_shipped.sh instead (the
shipped scenarios as shipped, and the watched saved controllers): a line per
scenario with its last 3 generations, best so far and the random networks'
mean (from data/simulation.csv), and a line per watched controller with its
evaluations."""
import argparse, csv, json, re, statistics, sys
from pathlib import Path

SCENARIOS = ["food_gathering", "wall_following", "obstacle_avoidance"]
ALGS = ["gnarl-classic", "gnarl-island", "eant", "neat", "one-neat", "random-search"]
ONLINE = ", online settings¹"
FIRST = 10  # evaluations kept per run: the random baseline and the prefix check
FIELDS = ["scenario", "algorithm", "seed", "evaluations", "best", "last10_mean", "first", "reevaluations"]
# simulation_shipped.sh's runs: the shipped scenarios that evolve, and those
# that watch a saved controller (evolution off), each as shipped and with the
# re-evaluations' seed 100 (folders SCENARIO and SCENARIO-seed100).
SHIPPED = ["food_gathering", "wall_following", "obstacle_avoidance"]
WATCHED = ["watch_saved_network", "watch_food_gatherer"]
# The stored run (data/simulation.csv) a watched network is the best network
# of: its seed-100 evaluations must be that run's stored re-evaluations.
WATCHED_FROM = {"watch_food_gatherer": ("food_gathering", "neat", "5")}
SHIPPED_FIELDS = ["scenario", "controller", "seed", "kind", "number", "evaluations", "best", "mean", "median",
                  "bestSoFar", "fitness", "time"]
RESULTS = Path(__file__).resolve().parent
SCENARIO_DIR = RESULTS.parent.parent / "scenarios"
LAST = 3  # generations per shipped scenario on the page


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


def controller_param(scenario, name):
    """The value of the shipped scenario's controller parameter `name` (read
    as text: the scenarios' comments hold "--", which XML parsers refuse)."""
    text = re.sub(r"<!--.*?-->", "", (SCENARIO_DIR / f"{scenario}.xml").read_text(), flags=re.S)
    values = re.findall(rf'<Param name="{re.escape(name)}" value="([^"]*)"/>', text)
    if len(values) == 1:
        return values[0]
    sys.exit(f"scenarios/{scenario}.xml: no controller parameter {name}")


def one_log(run, name):
    """The single controller log `name` of a run folder of simulation_shipped.sh."""
    files = sorted(run.glob(f"*/{name}"))
    if len(files) != 1:
        sys.exit(f"{run}: expected one */{name}, found {len(files)}")
    return files[0]


def collect_shipped(out):
    """Every generation of the shipped scenarios' runs and every evaluation
    of the watched controllers, as records (texts as logged)."""
    records = []
    runs = [(scen, scen) for scen in SHIPPED] + [(scen, run) for scen in WATCHED for run in (scen, f"{scen}-seed100")]
    for scen, folder in runs:
        run = out / folder
        with open(run / "manifest.json") as f:
            seed = str(json.load(f)["seed"])
        watched = scen in WATCHED
        common = {"scenario": scen, "seed": seed,
                  "controller": controller_param(scen, "network" if watched else "algorithm")}
        with open(one_log(run, "evaluations.csv" if watched else "generations.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        if watched:
            rows = [r for r in rows if r["phase"] == "watch"]
        if not rows:
            sys.exit(f"{run}: no {'watched evaluations' if watched else 'generations'} logged")
        for r in rows:
            rec = dict.fromkeys(SHIPPED_FIELDS, "") | common
            if watched:
                rec |= {"kind": "watch", "number": r["evaluation"], "fitness": r["fitness"], "time": r["time"]}
            else:
                rec |= {"kind": "generation", "number": r["generation"]}
                rec |= {k: r[k] for k in ["evaluations", "best", "mean", "median", "bestSoFar", "time"]}
            records.append(rec)
    return records


def random_level(scenario):
    """The random networks' mean in the 5-seed tables (random-search's first
    10 evaluations, mean over seeds of the stored runs)."""
    runs = [r for r in load(RESULTS / "data" / "simulation.csv")
            if r["scenario"] == scenario and r["algorithm"] == "random-search"]
    return statistics.mean(statistics.mean(float(t) for t in r["first"].split()) for r in runs)


def print_shipped(records):
    def figures(rows, key):
        return ", ".join(f"{float(r[key]):.3f}" for r in rows)

    for scen in SHIPPED:
        gens = sorted((r for r in records if r["scenario"] == scen), key=lambda r: int(r["number"]))[-LAST:]
        if not gens:
            continue
        print(f"- `{scen}.xml` ({gens[0]['controller']}, seed {gens[0]['seed']}): generations "
              f"{gens[0]['number']}-{gens[-1]['number']} best {figures(gens, 'best')}, mean {figures(gens, 'mean')}; "
              f"best of the run's {gens[-1]['evaluations']} evaluations {float(gens[-1]['bestSoFar']):.3f}; "
              f"random networks {random_level(scen):.3f}")
    watches = dict.fromkeys((r["scenario"], r["seed"]) for r in records if r["kind"] == "watch")
    for scen, seed in watches:
        evals = sorted((r for r in records if (r["scenario"], r["seed"]) == (scen, seed)), key=lambda r: int(r["number"]))
        line = (f"- `{scen}.xml` (`{evals[0]['controller']}`, evolution off, seed {seed}): "
                f"evaluations {figures(evals, 'fitness')}, mean {statistics.mean(float(r['fitness']) for r in evals):.3f}")
        if seed == "100" and scen in WATCHED_FROM:
            key = WATCHED_FROM[scen]
            stored = [r["reevaluations"] for r in load(RESULTS / "data" / "simulation.csv")
                      if (r["scenario"], r["algorithm"], r["seed"]) == key]
            now = " ".join(r["fitness"] for r in evals)
            if stored != [now]:
                sys.exit(f"{scen}.xml with seed 100 evaluates {now}, not the re-evaluations stored for "
                         f"{'/'.join(key)} in data/simulation.csv ({stored})")
            line += f", the re-evaluation of {'/'.join(key)} stored in data/simulation.csv"
        print(line)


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
    p.add_argument("--shipped", action="store_true", help="the runs (or stored runs) are simulation_shipped.sh's")
    p.add_argument("--check-prefix", type=Path, help="compare the runs' first evaluations with this stored CSV file")
    a = p.parse_args()
    if (a.out is None) == (a.stored is None):
        p.error("give either OUT_DIR or --from FILE")
    if a.swarm and a.shipped:
        p.error("give --swarm or --shipped, not both")
    if a.shipped and (a.online is not None or a.check_prefix is not None):
        p.error("--shipped takes neither --online nor --check-prefix (compare a re-run's --store file instead)")
    show = print_swarm if a.swarm else print_shipped if a.shipped else print_tables
    if a.stored is not None:
        show(load(a.stored))
        return
    # A prefix may be shorter than the 20 evaluations a summary needs.
    least = 1 if a.check_prefix is not None else 20
    if a.shipped:
        records = collect_shipped(a.out)
    elif a.swarm:
        records = collect_swarm(a.out, least)
    else:
        records = collect(a.out, ALGS, "")
    if a.online is not None:
        records += collect(a.online, ["gnarl-classic", "gnarl-island"], ONLINE)
    if a.check_prefix is not None:
        check_prefix(records, a.check_prefix)
        return
    if a.store is not None:
        tmp = a.store.with_name(a.store.name + ".tmp")
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=SHIPPED_FIELDS if a.shipped else FIELDS, lineterminator="\n")
            w.writeheader()
            w.writerows(records)
        tmp.replace(a.store)
    show(records)


main()
