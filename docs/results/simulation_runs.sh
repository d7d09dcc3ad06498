#!/bin/sh
# The headless runs behind docs/results/simulation.md: every single-robot
# scenario x algorithm x seed 1..5, SECONDS simulated seconds each, 2 at a time.
#   docs/results/simulation_runs.sh BUILD_DIR OUT_DIR [SECONDS]
# Environment: ALGS (default: all six algorithms below), GNARL_PARAMS (extra
# <Param> elements for both GNARL variants, e.g. the online settings of
# docs/results/simulation.md), SEEDS (default: 1 2 3 4 5), JOBS (runs at a
# time, default 2).
# Variants of the shipped scenarios differ only in the algorithm (EANT gets
# mu=2, lambda=5 so a population of 10 fits; GNARL on food MaxFitness=10) and run without the early stop
# (stopEvolutionFitness removed) so that every run has the same length.
set -eu
BUILD=$1
OUT=$2
SECONDS_SIM=${3:-1800}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$OUT/scenarios"
jobs="$OUT/jobs.txt"
: > "$jobs"
for scen in food_gathering wall_following obstacle_avoidance; do
  for alg in ${ALGS:-gnarl-classic gnarl-island eant neat one-neat random-search}; do
    f="$OUT/scenarios/${scen}_$alg.xml"
    extra=""
    [ "$alg" = eant ] && extra='<Param name="mu" value="2"/><Param name="lambda" value="5"/>'
    # NEAT's units of these runs (its defaults until 2026-12-15); the shipped
    # scenarios name them too.
    [ "$alg" = neat ] && extra='<Param name="HiddenActivation" value="linear"/><Param name="OutputActivation" value="linear"/><Param name="WeightScale" value="1"/>'
    # GNARL's fmax for the unbounded food fitness (see food_gathering.xml).
    case $scen/$alg in food_gathering/gnarl-*) extra='<Param name="MaxFitness" value="10"/>' ;; esac
    case $alg in gnarl-*) extra="$extra${GNARL_PARAMS:-}" ;; esac
    # The shipped scenarios' NEAT units go; $extra gives them back to neat.
    sed -e '/<!-- The units of the runs/,/-->/d' -e '/name="HiddenActivation"/d' -e '/name="OutputActivation"/d' \
        -e '/name="WeightScale"/d' \
        -e "s|<Param name=\"algorithm\" value=\"[^\"]*\"/>|<Param name=\"algorithm\" value=\"$alg\"/>$extra|" \
        -e '/stopEvolutionFitness/d' "$SRC/scenarios/$scen.xml" > "$f"
    mkdir -p "$OUT/$scen/$alg"  # swarmsim creates only the seed's own folder
    for seed in ${SEEDS:-1 2 3 4 5}; do
      echo "$f $OUT/$scen/$alg/$seed $seed" >> "$jobs"
    done
  done
done
# --force: a re-run into the same OUT_DIR replaces its runs.
# --checkpoint-every 0: the stored runs were made without checkpoints, and the
# interval is part of a run's definition (docs/checkpoints.md).
xargs -P "${JOBS:-2}" -L 1 sh -c "\"$BUILD/src/sim/swarmsim\" \"\$0\" --seconds $SECONDS_SIM --seed \"\$2\" --output \"\$1\" --quiet --force --checkpoint-every 0" < "$jobs"
