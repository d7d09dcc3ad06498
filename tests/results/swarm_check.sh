#!/bin/sh
# docs/results/swarm.md regenerates (ctest label results):
#  - every generated block of the page is what the stored runs
#    (data/swarm.csv.gz) print: docs/results/swarm_page.sh on a copy of the
#    page leaves it unchanged;
#  - a re-run of the first 200 simulated seconds of seed 1 of every stored
#    condition (scripts/swarm_exchange_variant.sh's files) gives exactly the
#    stored first evaluations of every robot and the networks it heard.
#   tests/results/swarm_check.sh BUILD_DIR
set -eu
BUILD=$1
SRC=$(cd "$(dirname "$0")/../.." && pwd)
RESULTS=$SRC/docs/results
OUT=$(mktemp -d "${TMPDIR:-/tmp}/annevo-swarm-check.XXXXXX")
trap 'rm -rf "$OUT"' EXIT
python=python3
[ -x /usr/bin/python3 ] && python=/usr/bin/python3
fail() {
  echo "swarm_check: $*" >&2
  exit 1
}

cp "$RESULTS/swarm.md" "$OUT/swarm.md"
"$RESULTS/swarm_page.sh" "$OUT/swarm.md" "$OUT"
if ! diff -u "$RESULTS/swarm.md" "$OUT/swarm.md" >&2; then
  fail "docs/results/swarm.md is not what its stored runs print (above: - the page, + docs/results/swarm_page.sh)"
fi
echo "swarm_check: every generated block of docs/results/swarm.md is what data/swarm.csv.gz prints"

pairs=""
for mode in on off better every5s; do
  "$SRC/scripts/swarm_exchange_variant.sh" "$mode" > "$OUT/$mode.xml"
  mkdir "$OUT/$mode"
  "$BUILD/src/sim/swarmsim" "$OUT/$mode.xml" --seed 1 --seconds 200 --output "$OUT/$mode/seed-1" --quiet \
    --checkpoint-every 0
  pairs="$pairs $mode=$OUT/$mode"
done
# The pilot's runs are exchange off too (seeds 1 and 4).
# shellcheck disable=SC2086 # one NAME=DIR word per condition
"$python" "$RESULTS/swarm_store.py" check-prefix "$RESULTS/data/swarm.csv.gz" $pairs pilot="$OUT/off"
