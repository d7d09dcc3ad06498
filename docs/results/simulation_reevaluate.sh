#!/bin/sh
# Re-evaluates the best network of every run of simulation_runs.sh: the run's
# best.dot drives the robot of the same scenario with evolution off
# (evolve=false) for 3 evaluations from the start pose; the log goes to
# RUN/reevaluation/. The best single evaluation of a noisy online run is an
# optimistic estimate; this is the controller's actual score.
#   docs/results/simulation_reevaluate.sh BUILD_DIR OUT_DIR
# Environment: JOBS (runs at a time, default 2).
set -eu
BUILD=$1
OUT=$2
SRC=$(cd "$(dirname "$0")/../.." && pwd)
jobs="$OUT/reeval_jobs.txt"
: > "$jobs"
for scen in food_gathering wall_following obstacle_avoidance; do
  ticks=$(sed -n 's|.*name="ticksPerDriver" value="\([0-9]*\)".*|\1|p' "$SRC/scenarios/$scen.xml")
  secs=$((ticks * 3 / 100))
  for best in "$OUT/$scen"/*/*/*/best.dot; do
    run=$(dirname "$(dirname "$best")")
    # The network file gives its own units: the algorithm's parameters go.
    sed -e '/PopulationSize/d; /stopEvolutionFitness/d; /reevaluate/d; /name="resetBetweenEvaluations"/d' \
        -e '/<!-- The units of the runs/,/-->/d' -e '/name="HiddenActivation"/d' -e '/name="OutputActivation"/d' \
        -e '/name="WeightScale"/d' \
        -e "s|<Param name=\"algorithm\" value=\"[^\"]*\"/>|<Param name=\"evolve\" value=\"false\"/><Param name=\"network\" value=\"$best\"/><Param name=\"resetBetweenEvaluations\" value=\"true\"/>|" \
        "$SRC/scenarios/$scen.xml" > "$run/watch.xml"
    echo "$run/watch.xml $run/reevaluation $secs" >> "$jobs"
  done
done
# --force: a re-run replaces the re-evaluation.
xargs -P "${JOBS:-2}" -L 1 sh -c "\"$BUILD/src/sim/swarmsim\" \"\$0\" --seconds \"\$2\" --seed 100 --output \"\$1\" --quiet --force --checkpoint-every 0" < "$jobs"
