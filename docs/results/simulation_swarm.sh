#!/bin/sh
# The swarm runs behind docs/results/simulation.md ("Swarm"): the shipped
# scenarios/swarm_food_gathering.xml (4 e-pucks, each evolving its own
# controller online) with seeds 1..5, SECONDS simulated each, 2 at a time;
# then a summary per run: the mean of each robot's first 10 evaluations
# (random networks) and of its last 10.
#   docs/results/simulation_swarm.sh BUILD_DIR OUT_DIR [SECONDS]
set -eu
BUILD=$1
OUT=$2
SECONDS_SIM=${3:-3600}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$OUT"
# --force: a re-run into the same OUT_DIR replaces its runs.
for seed in 1 2 3 4 5; do echo "$seed"; done |
  xargs -P 2 -I{} "$BUILD/src/sim/swarmsim" "$SRC/scenarios/swarm_food_gathering.xml" --seconds "$SECONDS_SIM" \
    --seed {} --output "$OUT/{}" --quiet --force
python3 - "$OUT" <<'PY'
import csv, statistics, sys
from pathlib import Path
out = Path(sys.argv[1])
print("| seed | robot | evaluations | first 10: mean | last 10: mean | best evaluation |")
print("|---|---|---:|---:|---:|---:|")
firsts, lasts = [], []
for run in sorted(out.iterdir(), key=lambda p: p.name):
    for log in sorted(run.glob("forager*/evaluations.csv")):
        f = [float(r["fitness"]) for r in csv.DictReader(open(log)) if r["phase"] == "evolution"]
        if len(f) < 20:
            continue
        firsts.append(statistics.mean(f[:10]))
        lasts.append(statistics.mean(f[-10:]))
        print(f"| {run.name} | {log.parent.name} | {len(f)} | {firsts[-1]:.3f} | {lasts[-1]:.3f} | {max(f):.3f} |")
if firsts:
    print(f"\nAll robots: first 10 evaluations {statistics.mean(firsts):.3f} ± {statistics.stdev(firsts):.3f}, "
          f"last 10 {statistics.mean(lasts):.3f} ± {statistics.stdev(lasts):.3f}; last > first for "
          f"{sum(l > f for f, l in zip(firsts, lasts))} of {len(firsts)} robots")
PY
