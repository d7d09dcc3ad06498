#!/usr/bin/env bash
# Records what the build computes, so a refactoring can show that results did
# not move: every shipped experiment file's --check, short benchmark runs of
# every algorithm on three tasks (fixed seeds), one short experiment with its
# JSON and Markdown, and every shipped scenario for a few simulated seconds
# (fixed seed, logs, trace and best networks).
#
#   scripts/record_outputs.sh BUILD_DIR OUT_DIR
#   diff -r OUT_BEFORE OUT_AFTER      # empty when nothing moved
#
# Times, and absolute paths of this machine, are the only things filtered out.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:?usage: record_outputs.sh BUILD_DIR OUT_DIR}" && pwd)
out=${2:?usage: record_outputs.sh BUILD_DIR OUT_DIR}
[ -e "$out" ] && { echo "record_outputs: $out exists; expected a new folder" >&2; exit 2; }
mkdir -p "$out"/check "$out"/bench "$out"/experiment "$out"/scenarios
out=$(cd "$out" && pwd)
annevo=$build/src/tools/annevo
swarmsim=$build/src/sim/swarmsim
cd "$root"

for f in experiments/*.json; do
  "$annevo" experiment "$f" --check >"$out/check/$(basename "$f" .json).txt"
done

algorithms=$("$annevo" algorithms --json | python3 -c 'import json,sys; print(" ".join(a["name"] for a in json.load(sys.stdin)))')
for a in $algorithms; do
  for t in xor spv dpnv; do
    "$annevo" benchmark --task "$t" --algorithm "$a" --runs 3 --seed 11 --max-evaluations 4000 --threads 2 \
      --json "$out/bench/$t-$a.json" >"$out/bench/$t-$a.txt"
  done
done
"$annevo" benchmark --task dpnv --algorithm neat --runs 2 --seed 5 --max-evaluations 3000 --fitness gruau \
  --json "$out/bench/dpnv-neat-gruau.json" >"$out/bench/dpnv-neat-gruau.txt"

"$annevo" experiment experiments/random_search_spv.json --runs 3 --threads 2 \
  --json "$out/experiment/random_search_spv.json" --markdown "$out/experiment/random_search_spv.md" \
  >"$out/experiment/random_search_spv.txt"

for s in scenarios/*.xml; do
  name=$(basename "$s" .xml)
  "$swarmsim" "$s" --seconds 30 --seed 3 --quiet --output "$out/scenarios/$name" \
    --trace "$out/scenarios/$name.trace.csv" >/dev/null
done

# Paths of this checkout and build are not results, nor CPU times (the
# benchmark's "CPU seconds" line, the JSON files' "timing").
grep -rlIF "$root" "$out" 2>/dev/null | while read -r f; do sed -i "s#$root#ROOT#g" "$f"; done || true
find "$out" -name '*.txt' -exec sed -i '/^CPU seconds:/d' {} +
find "$out" -name '*.json' -print0 | xargs -0 python3 -c '
import json, sys
for f in sys.argv[1:]:
    d = json.load(open(f))
    d.pop("timing", None)
    for r in d.get("rows", []):
        r.pop("timing", None)
    json.dump(d, open(f, "w"), indent=2)
'
echo "recorded: $out"
