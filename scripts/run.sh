#!/usr/bin/env bash
# Sets up the machine, builds, and runs the main job on the shipped default:
# one e-puck evolving its food-gathering controller online in swarmsim,
# headless. Results (CSV logs, best networks as .dot/.png, the scene of every
# 10th tick) go to runs/food_gathering/ (runs/food_gathering-2/, -3/... when
# an earlier run is there: it is kept), and the last line is the path of its
# HTML report (annevo report, docs/report.md).
#   scripts/run.sh [SCENARIO.xml] [swarmsim flags...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh" >/dev/null
scenario=$root/scenarios/food_gathering.xml
if [ $# -gt 0 ] && [[ "$1" == *.xml ]]; then scenario=$1; shift; fi
out=$root/runs/$(basename "$scenario" .xml)
# swarmsim refuses a folder that holds an earlier run: take the next free name.
if [ -e "$out" ]; then
  i=2
  while [ -e "$out-$i" ]; do i=$((i + 1)); done
  out=$out-$i
fi
mkdir -p "$root/runs"  # swarmsim creates only the run's own folder
"$root/build/src/sim/swarmsim" "$scenario" --output "$out" --scene-every 10 "$@"
echo "results: $out"
"$root/build/src/tools/annevo" report "$out" -o "$out/report.html" >/dev/null
echo "report: $out/report.html"
