#!/bin/sh
# docs/results/simulation.md regenerates (ctest label results): its "random
# networks" rows are the first 10 evaluations of random-search in seeds 1..5
# of every scenario, so a short prefix of those recorded runs (200 simulated
# seconds each, made by the page's own simulation_runs.sh and summarised by
# simulation_summary.py) must print exactly the rows on the page.
#   tests/results/simulation_prefix.sh BUILD_DIR
set -eu
BUILD=$1
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=$(mktemp -d "${TMPDIR:-/tmp}/annevo-simulation-prefix.XXXXXX")
trap 'rm -rf "$OUT"' EXIT
ALGS=random-search "$SRC/docs/results/simulation_runs.sh" "$BUILD" "$OUT" 200
python3 "$SRC/docs/results/simulation_summary.py" "$OUT" | grep -F '*random networks*' > "$OUT/now.txt"
grep -F '*random networks*' "$SRC/docs/results/simulation.md" > "$OUT/page.txt"
if [ "$(wc -l < "$OUT/now.txt")" -ne 3 ] || ! diff -u "$OUT/page.txt" "$OUT/now.txt"; then
  echo "simulation_prefix: the random-network rows of docs/results/simulation.md (above) differ from what the build gives (below)" >&2
  exit 1
fi
echo "simulation_prefix: the 3 random-network rows of docs/results/simulation.md regenerate (15 runs, 200 s each)"
