#!/bin/sh
# docs/results/simulation.md's "The shipped scenarios" and "Evolved
# controllers, seen" regenerate (ctest label results):
#  - every figure line that simulation_summary.py --shipped prints from the
#    stored runs (data/simulation_shipped.csv) is a line of the page;
#  - a re-run of the shipped scenarios and of the watched saved controllers
#    with the current build (docs/results/simulation_shipped.sh, the runs in
#    full: about 15 s of CPU) stores exactly that file, every generation's
#    and every watched evaluation's figures text for text.
#   tests/results/simulation_shipped.sh BUILD_DIR
set -eu
BUILD=$1
SRC=$(cd "$(dirname "$0")/../.." && pwd)
RESULTS=$SRC/docs/results
PAGE=$RESULTS/simulation.md
STORED=$RESULTS/data/simulation_shipped.csv
OUT=$(mktemp -d "${TMPDIR:-/tmp}/annevo-simulation-shipped.XXXXXX")
trap 'rm -rf "$OUT"' EXIT
fail() {
  echo "simulation_shipped: $*" >&2
  exit 1
}

python3 "$RESULTS/simulation_summary.py" --shipped --from "$STORED" > "$OUT/figures.txt"
[ "$(grep -c '^- `' "$OUT/figures.txt")" -eq 7 ] || fail "simulation_summary.py --shipped printed not the 7 lines of 3 shipped and 4 watched runs"
if grep -Fxv -f "$PAGE" "$OUT/figures.txt" > "$OUT/missing.txt"; then
  cat "$OUT/missing.txt" >&2
  fail "docs/results/simulation.md lacks the lines above, which simulation_summary.py --shipped --from data/simulation_shipped.csv prints"
fi
echo "simulation_shipped: the shipped-scenario and watched-controller lines of docs/results/simulation.md are the stored runs'"

STORE=$OUT/now.csv "$RESULTS/simulation_shipped.sh" "$BUILD" "$OUT/runs" > "$OUT/now.txt"
if ! diff "$STORED" "$OUT/now.csv" > "$OUT/diff.txt"; then
  cat "$OUT/diff.txt" >&2
  fail "a re-run of docs/results/simulation_shipped.sh differs from data/simulation_shipped.csv (< stored, > now); its figures now:
$(cat "$OUT/now.txt")"
fi
echo "simulation_shipped: a re-run gives data/simulation_shipped.csv exactly ($(($(wc -l < "$STORED") - 1)) generations and watched evaluations)"
