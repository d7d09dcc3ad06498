#!/bin/sh
# The swarm runs behind docs/results/simulation.md ("Swarm"): the shipped
# scenarios/swarm_food_gathering.xml (4 e-pucks, each evolving its own
# controller online) with seeds 1..5, SECONDS simulated each, 2 at a time;
# then a summary per run: the mean of each robot's first 10 evaluations
# (random networks) and of its last 10.
#   docs/results/simulation_swarm.sh BUILD_DIR OUT_DIR [SECONDS]
# Environment: SEEDS (default: 1 2 3 4 5), JOBS (runs at a time, default 2),
# STORE (also write every robot's figures to this CSV file,
# simulation_summary.py --store).
set -eu
BUILD=$1
OUT=$2
SECONDS_SIM=${3:-3600}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$OUT"
# --force: a re-run into the same OUT_DIR replaces its runs. --checkpoint-every 0:
# the stored runs were made without checkpoints (docs/checkpoints.md).
for seed in ${SEEDS:-1 2 3 4 5}; do echo "$seed"; done |
  xargs -P "${JOBS:-2}" -I{} "$BUILD/src/sim/swarmsim" "$SRC/scenarios/swarm_food_gathering.xml" --seconds "$SECONDS_SIM" \
    --seed {} --output "$OUT/{}" --quiet --force --checkpoint-every 0
python3 "$SRC/docs/results/simulation_summary.py" --swarm "$OUT" ${STORE:+--store "$STORE"}
