#!/bin/sh
# Writes every generated block of docs/results/swarm.md (and its plots) from
# the stored runs, data/swarm.csv.gz (swarm_store.py): the comparison of the
# shipped file with the isolated runs, the run-length check, and the earlier
# settings, some of them at the lengths they were first run at (--until: the
# first S seconds of a stored run are the run of length S).
#   docs/results/swarm_page.sh [PAGE.md [PLOT_DIR]]   (default: the page and its folder)
# STORE=FILE reads other stored runs.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
page=${1:-$here/swarm.md}
plots=${2:-$here}
store=${STORE:-$here/data/swarm.csv.gz}
python=python3
[ -x /usr/bin/python3 ] && python=/usr/bin/python3
summary() { "$python" "$here/swarm_summary.py" "$@" > /dev/null; }
# The result: the shipped file (exchange on, accept best) against exchange off.
summary "$store:on" "$store:off" "$page" "$plots/swarm_fitness.png"
"$python" "$here/swarm_plateau.py" "$store:off" "$page" > /dev/null
"$python" "$here/swarm_plateau.py" "$store:off" "$page" --until 3600 --block plateau-3600 > /dev/null
# The pilot that chose the length: two isolated runs of 21,600 s read at candidate lengths.
"$python" "$here/swarm_plateau.py" "$store:pilot" "$page" --block pilot \
  --lengths 3600,5400,7200,9000,10800,14400,18000,21600 > /dev/null
# exchangeAccept=better, at 3,600, 2,000 and 900 s.
summary "$store:better" "$store:off" "$page" "$plots/swarm_fitness_better.png" --until 3600 --block better-3600 \
  --on "exchange on (accept better)"
summary "$store:better" "$store:off" "$page" --until 2000 --block better-2000 --on "exchange on (accept better)"
summary "$store:better" "$store:off" "$page" --until 900 --block better-900 --on "exchange on (accept better)"
# A broadcast every 5 s (900 s runs).
summary "$store:every5s" "$store:off" "$page" --until 900 --block every5s --on "exchange every 5 s (accept better)"
# accept best against accept better, same seeds, 3,600 s.
summary "$store:on" "$store:better" "$page" --until 3600 --block best-vs-better --on "accept best" \
  --off "accept better" --random "$store:off"
# The shipped setting over the first 3,600 s (the length of the earlier comparisons).
summary "$store:on" "$store:off" "$page" --until 3600 --block best-3600
