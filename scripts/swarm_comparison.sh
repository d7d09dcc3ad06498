#!/bin/sh
# The swarm comparison of docs/results/swarm.md in one command:
# scenarios/swarm_exchange.xml as shipped (exchange on) and with exchange off
# for the scenario's duration, plus the two earlier settings the page
# reports (scripts/swarm_exchange_variant.sh better for 3,600 s, every5s for
# 900 s), SEEDS each, and the run-length pilot (exchange off, seeds 1 and 4,
# 21,600 s), as two swarmsim processes at once (both cores: on then better,
# off then every5s then the pilot); then docs/results/swarm_store.py stores every
# robot's evaluations in STORE and docs/results/swarm_page.sh writes the
# page's numbers, plots and run-length check from it.
#   scripts/swarm_comparison.sh [OUT [SEEDS]]   (default runs/swarm_comparison, 1-30)
# BUILD=DIR picks the build tree (default build/); STORE=FILE the stored runs
# (default docs/results/data/swarm.csv.gz, which the page is made from).
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$here/build}
out=${1:-runs/swarm_comparison}
seeds=${2:-1-30}
store=${STORE:-$here/docs/results/data/swarm.csv.gz}
swarmsim="$build/src/sim/swarmsim"
[ -x "$swarmsim" ] || { echo "swarm_comparison.sh: no $swarmsim (build first)" >&2; exit 2; }
if [ -e "$out" ]; then echo "swarm_comparison.sh: $out exists (give a new folder)" >&2; exit 2; fi
mkdir -p "$out"
for mode in on off better every5s; do
  "$here/scripts/swarm_exchange_variant.sh" "$mode" > "$out/swarm_exchange_$mode.xml"
done
# The stored runs were made without checkpoints, and the checkpoint interval
# is part of a run's definition (docs/checkpoints.md): --checkpoint-every 0.
run() {  # MODE [swarmsim flags]
  mode=$1
  shift
  "$swarmsim" "$out/swarm_exchange_$mode.xml" --seeds "$seeds" --workers 1 --output "$out/$mode" \
    --checkpoint-every 0 "$@" > "$out/$mode.log" 2>&1
}
(run on && run better --seconds 3600) &
lane1=$!
(run off && run every5s --seconds 900 && "$swarmsim" "$out/swarm_exchange_off.xml" --seeds 1,4 --workers 1 \
  --output "$out/pilot" --checkpoint-every 0 --seconds 21600 > "$out/pilot.log" 2>&1) &
lane2=$!
status=0
wait "$lane1" || status=1
wait "$lane2" || status=1
[ "$status" -eq 0 ] || { echo "swarm_comparison.sh: a run failed, see $out/*.log" >&2; exit 1; }
# Debian's python3 has python3-scipy and python3-matplotlib (scripts/setup.sh).
python=python3
[ -x /usr/bin/python3 ] && python=/usr/bin/python3
"$python" "$here/docs/results/swarm_store.py" write "$store" \
  on="$out/on" off="$out/off" better="$out/better" every5s="$out/every5s" pilot="$out/pilot"
STORE=$store "$here/docs/results/swarm_page.sh"
