#!/bin/sh
# The runs behind docs/results/simulation.md's "The shipped scenarios" and
# "Evolved controllers, seen": the three single-robot scenarios exactly as
# shipped (their own seed, duration and early stop), and the scenarios that
# watch the shipped wall follower and food gatherer (evolution off) as
# shipped and with seed 100 (the seed of simulation_reevaluate.sh's
# re-evaluations), 2 at a time; then the page's figures
# (simulation_summary.py --shipped).
#   docs/results/simulation_shipped.sh BUILD_DIR OUT_DIR
# Environment: JOBS (runs at a time, default 2), STORE (also write every
# generation's and every watched evaluation's figures to this CSV file,
# simulation_summary.py --store).
set -eu
BUILD=$1
OUT=$2
SRC=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$OUT"
# One run a line: scenario, output folder (OUT_DIR/SCENARIO[-seedS]), seed
# flags. --force: a re-run into the same OUT_DIR replaces its runs.
# --checkpoint-every 0: the stored runs were made without checkpoints
# (docs/checkpoints.md).
printf '%s\n' "food_gathering food_gathering" "wall_following wall_following" \
  "obstacle_avoidance obstacle_avoidance" "watch_saved_network watch_saved_network" \
  "watch_saved_network watch_saved_network-seed100 --seed 100" \
  "watch_food_gatherer watch_food_gatherer" "watch_food_gatherer watch_food_gatherer-seed100 --seed 100" |
  xargs -P "${JOBS:-2}" -L 1 sh -c "out=\$1; shift; \"$BUILD/src/sim/swarmsim\" \"$SRC/scenarios/\$0.xml\" \
    --output \"$OUT/\$out\" --quiet --force --checkpoint-every 0 \"\$@\""
python3 "$SRC/docs/results/simulation_summary.py" --shipped "$OUT" ${STORE:+--store "$STORE"}
