#!/usr/bin/env bash
# Builds and runs the libFuzzer targets (docs/fuzzing.md).
#   scripts/fuzz.sh [--build-dir DIR] [--build-only | --no-build] [--fresh]
#                   [--runs N | --seconds S] [TARGET...] [-- LIBFUZZER_FLAGS...]
# TARGET is nninput, scenario or experiment (default: all three, one after the
# other). The build (clang, -DANNEVO_FUZZ=ON) goes to DIR (default
# build-fuzz). Each target starts from its seed corpus tests/fuzz/corpus/TARGET;
# inputs that reach new code are kept in DIR/corpus/TARGET (--fresh empties
# it first), crashing inputs go to DIR/artifacts/. Default: --runs 2000, as
# the test suite runs it (ctest label fuzz). Exit status non-zero on a finding.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build-fuzz
build_step=1
run_step=1
fresh=0
limit=(-runs=2000)
targets=()
extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --build-only) run_step=0; shift ;;
    --no-build) build_step=0; shift ;;
    --fresh) fresh=1; shift ;;
    --runs) limit=(-runs="$2"); shift 2 ;;
    --seconds) limit=(-max_total_time="$2"); shift 2 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --) shift; extra=("$@"); break ;;
    nninput|scenario|experiment) targets+=("$1"); shift ;;
    *) echo "fuzz.sh: unknown argument '$1' (expected --build-dir DIR, --build-only, --no-build, --fresh, --runs N, --seconds S, nninput, scenario, experiment or -- FLAGS)" >&2; exit 2 ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(nninput scenario experiment)

if [ $build_step -eq 1 ]; then
  if [ ! -f "$build/CMakeCache.txt" ]; then
    CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DANNEVO_FUZZ=ON -DANNEVO_BUILD_SIM=OFF \
      -DANNEVO_BUILD_TESTS=OFF -DANNEVO_BUILD_BENCH=OFF >/dev/null
  fi
  if ! cmake --build "$build" --target fuzz_targets -j"$(nproc)" >"$build/build.log" 2>&1; then
    grep -E -A5 'error|FAILED' "$build/build.log" | head -n 60 >&2
    echo "fuzz.sh: the fuzz build failed (log $build/build.log)" >&2
    exit 1
  fi
fi
[ $run_step -eq 1 ] || exit 0

status=0
for t in "${targets[@]}"; do
  exe=$build/tests/fuzz/fuzz_$t
  [ -x "$exe" ] || { echo "fuzz.sh: $exe was not built (run without --no-build)" >&2; exit 2; }
  corpus=$build/corpus/$t
  [ $fresh -eq 0 ] || rm -rf "$corpus"
  mkdir -p "$corpus" "$build/artifacts"
  dict=()
  [ ! -f "$root/tests/fuzz/$t.dict" ] || dict=(-dict="$root/tests/fuzz/$t.dict")
  echo "fuzz.sh: fuzz_$t ${limit[*]} (seed corpus tests/fuzz/corpus/$t)"
  # -seed=1: a short run explores the same inputs every time; a hang is an
  # input that takes more than 10 s.
  if ! ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1} \
      "$exe" -seed=1 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "${limit[@]}" "${dict[@]}" \
      -artifact_prefix="$build/artifacts/$t-" "${extra[@]}" "$corpus" "$root/tests/fuzz/corpus/$t" 2>"$build/fuzz_$t.log"; then
    tail -n 60 "$build/fuzz_$t.log" >&2
    echo "fuzz.sh: fuzz_$t found a problem: the input is in $build/artifacts/ (full log $build/fuzz_$t.log)" >&2
    status=1
  else
    grep -E '^#[0-9]+\s+DONE|^Done|stat::number_of_executed_units|stat::new_units_added' "$build/fuzz_$t.log" || true
  fi
done
exit $status
