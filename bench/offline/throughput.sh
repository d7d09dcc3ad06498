#!/bin/bash
# Throughput of swarmsim on this machine with 1 and 2 workers and 2 MPI ranks
# (docs/cluster.md, "Offline evolution: figures"), the tries interleaved:
#   - offline evolution: scenarios/offline_obstacle_avoidance.xml with 20
#     networks a generation and no best.png (the host's picture is not an
#     evaluation), --workers 1, --workers 2, mpirun -np 2;
#   - swarmsim obstacle_avoidance.xml --seconds 300 --seeds 1-4, --workers 1
#     and --workers 2.
# Prints each try's wall seconds, CPU seconds (user + system of every process
# it started) and the load average before it, then the medians and their
# ratios. Checks that every offline try wrote the same evaluations.csv.
#   bench/offline/throughput.sh [BUILD_DIR] [REPEATS]     (build, 3)
set -euo pipefail
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$source_dir/build}" && pwd)
repeats=${2:-3}
swarmsim=$build/src/sim/swarmsim
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

sed -e 's|<Param name="PopulationSize" value="10"/>|<Param name="PopulationSize" value="20"/><Param name="savePng" value="false"/>|' \
  "$source_dir/scenarios/offline_obstacle_avoidance.xml" >"$work/offline.xml"
grep -q 'value="20"' "$work/offline.xml"

declare -A walls cpus
# try NAME COMMAND...: runs it into $work/out, records wall and CPU seconds.
try() {
  local name=$1
  shift
  rm -rf "$work/out"
  local load
  load=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$@" --output "$work/out" --quiet >"$work/log" 2>&1 ||
    { cat "$work/log"; exit 1; }
  read -r wall user sys <"$work/time"
  local cpu
  cpu=$(python3 -c "print(round($user + $sys, 2))")
  walls[$name]+="$wall "
  cpus[$name]+="$cpu "
  printf '%-28s wall %6.2f s  cpu %6.2f s  load %s\n' "$name" "$wall" "$cpu" "$load"
  if [ -f "$work/out/avoider/evaluations.csv" ]; then
    if [ -f "$work/evaluations.csv" ]; then
      cmp -s "$work/out/avoider/evaluations.csv" "$work/evaluations.csv" || { echo "$name: other evaluations.csv"; exit 1; }
    else
      cp "$work/out/avoider/evaluations.csv" "$work/evaluations.csv"
    fi
  fi
}

for ((r = 1; r <= repeats; ++r)); do
  try "offline --workers 1" "$swarmsim" "$work/offline.xml" --workers 1
  try "offline --workers 2" "$swarmsim" "$work/offline.xml" --workers 2
  try "offline mpirun -np 2" mpirun --oversubscribe -np 2 "$swarmsim" "$work/offline.xml"
  try "seeds 1-4 --workers 1" "$swarmsim" "$source_dir/scenarios/obstacle_avoidance.xml" --seconds 300 --seeds 1-4 --workers 1
  try "seeds 1-4 --workers 2" "$swarmsim" "$source_dir/scenarios/obstacle_avoidance.xml" --seconds 300 --seeds 1-4 --workers 2
done

median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
echo "medians (wall s, cpu s) and throughput against 1 worker:"
for name in "offline --workers 1" "offline --workers 2" "offline mpirun -np 2" "seeds 1-4 --workers 1" "seeds 1-4 --workers 2"; do
  w=$(echo "${walls[$name]}" | median)
  c=$(echo "${cpus[$name]}" | median)
  base="${name%% --workers*}"
  base="${base%% mpirun*}"
  b=$(echo "${walls[$base --workers 1]}" | median)
  printf '%-28s %6.2f %6.2f  %.2fx\n' "$name" "$w" "$c" "$(python3 -c "print($b / $w)")"
done
