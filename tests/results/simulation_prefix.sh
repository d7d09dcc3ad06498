#!/bin/sh
# docs/results/simulation.md regenerates (ctest label results):
#  - its "random networks" rows are the first 10 evaluations of random-search
#    in seeds 1..5 of every scenario, so a short prefix of those recorded runs
#    (200 simulated seconds each, made by the page's own simulation_runs.sh
#    and summarised by simulation_summary.py) must print exactly the rows on
#    the page;
#  - its swarm table is what the stored runs (data/simulation_swarm.csv,
#    written by simulation_swarm.sh with STORE) print, and a short re-run of
#    the swarm's seed 1 (200 simulated seconds) begins with exactly the
#    stored runs' first evaluations of every robot.
#   tests/results/simulation_prefix.sh BUILD_DIR
set -eu
BUILD=$1
SRC=$(cd "$(dirname "$0")/../.." && pwd)
RESULTS=$SRC/docs/results
PAGE=$RESULTS/simulation.md
OUT=$(mktemp -d "${TMPDIR:-/tmp}/annevo-simulation-prefix.XXXXXX")
trap 'rm -rf "$OUT"' EXIT
fail() {
  echo "simulation_prefix: $*" >&2
  exit 1
}
# Every table line of what a command prints ($1: a file) is a line of the page.
on_page() {
  grep '^|' "$1" > "$OUT/lines.txt" || fail "$2 printed no table"
  if ! grep -Fxv -f "$PAGE" "$OUT/lines.txt" > "$OUT/missing.txt"; then
    return 0
  fi
  cat "$OUT/missing.txt" >&2
  fail "docs/results/simulation.md lacks the lines above, which $2 prints"
}

ALGS=random-search "$RESULTS/simulation_runs.sh" "$BUILD" "$OUT/random" 200
python3 "$RESULTS/simulation_summary.py" "$OUT/random" | grep -F '*random networks*' > "$OUT/now.txt"
[ "$(wc -l < "$OUT/now.txt")" -eq 3 ] || fail "expected 3 random-network rows"
on_page "$OUT/now.txt" "the random-search prefix (seeds 1-5, 200 s)"
echo "simulation_prefix: the 3 random-network rows of docs/results/simulation.md regenerate (15 runs, 200 s each)"

python3 "$RESULTS/simulation_summary.py" --swarm --from "$RESULTS/data/simulation_swarm.csv" > "$OUT/swarm.txt"
on_page "$OUT/swarm.txt" "simulation_summary.py --swarm --from data/simulation_swarm.csv"
grep -F 'All robots:' "$OUT/swarm.txt" > "$OUT/all.txt"
grep -Fxq -f "$OUT/all.txt" "$PAGE" || fail "docs/results/simulation.md lacks: $(cat "$OUT/all.txt")"
echo "simulation_prefix: the swarm table of docs/results/simulation.md is the stored runs'"

SEEDS=1 "$RESULTS/simulation_swarm.sh" "$BUILD" "$OUT/swarm" 200 > /dev/null
python3 "$RESULTS/simulation_summary.py" --swarm "$OUT/swarm" --check-prefix "$RESULTS/data/simulation_swarm.csv"
