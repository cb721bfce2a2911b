#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang, ASan + UBSan, in build-fuzz/) and runs each for
# SECONDS (default 60), one process at a time at low priority. A target that crashes is started
# again until its time is spent, so every crash input of the run is kept, in
# build-fuzz/artifacts/<target>/. Prints, and writes to build-fuzz/fuzz-summary.tsv, the
# executions and crash inputs per target. Once fixed, copy a crash input of <name>_fuzzer into
# tests/data/fuzz_regressions/<name>/: tests/data/fuzz_regression_test.cpp replays them all on
# the normal build.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]      e.g. scripts/fuzz.sh 600 rig_fuzzer
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TRIFUSE_FUZZ_BUILD_DIR:-$root/build-fuzz}"
seconds="${1:-60}"
shift || true

# Configured every run (cheap once cached), so a build dir made before a target was added or
# with other options follows this script. The learned layer is on for checkpoint_fuzzer
# (TRIFUSE_FUZZ_TORCH=OFF leaves it and that target out).
mkdir -p "$build"
CC="${CC:-clang-14}" CXX="${CXX:-clang++-14}" cmake -S "$root" -B "$build" -G Ninja \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRIFUSE_BUILD_FUZZERS=ON -DTRIFUSE_WITH_TORCH="${TRIFUSE_FUZZ_TORCH:-ON}" \
  -DTRIFUSE_BUILD_GEOMETRY=OFF -DBUILD_TESTING=OFF -DTRIFUSE_BUILD_BENCHMARKS=OFF \
  >"$build.configure.log" 2>&1 || { cat "$build.configure.log" >&2; exit 1; }
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$root"/fuzz/*_fuzzer.cpp; do
    t="$(basename "$f" .cpp)"
    [ "$t" = checkpoint_fuzzer ] && [ "${TRIFUSE_FUZZ_TORCH:-ON}" = OFF ] && continue
    targets+=("$t")
  done
fi
nice cmake --build "$build" --target "${targets[@]}"

# LibTorch's own leaks on a broken archive (fuzz/lsan_suppressions.txt says which).
export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$root/fuzz/lsan_suppressions.txt"
summary="$build/fuzz-summary.tsv"
printf 'target\tseconds\texecutions\tcrash_inputs\tcorpus_files\n' >"$summary"
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  logs="$build/logs/$t"
  mkdir -p "$corpus" "$artifacts" "$logs"
  cp -n "$root/fuzz/corpus/$t/"* "$corpus/" 2>/dev/null || true
  dict=()
  case "$t" in
    *_csv_fuzzer) dict=(-dict="$root/fuzz/csv_tokens.dict") ;;
    *) dict=(-dict="$root/fuzz/yaml_tokens.dict") ;;
  esac
  [ -f "$root/fuzz/$t.dict" ] && dict=(-dict="$root/fuzz/$t.dict")
  max_len=16384
  [ "$t" = checkpoint_fuzzer ] && { dict=(); max_len=262144; }  # whole checkpoints: 95-180 kB
  left=$seconds
  runs=0
  execs=0
  while [ "$left" -gt 0 ]; do
    runs=$((runs + 1))
    log="$logs/run$runs.log"
    start=$(date +%s)
    nice -n 10 "$build/fuzz/$t" "$corpus" "${dict[@]}" -max_total_time="$left" -timeout=10 \
      -rss_limit_mb=2048 -max_len="$max_len" -print_final_stats=1 -artifact_prefix="$artifacts/" \
      >"$log" 2>&1 || true
    n=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{s += $2} END {print s + 0}')
    execs=$((execs + n))
    elapsed=$(($(date +%s) - start))
    left=$((left - (elapsed > 0 ? elapsed : 1)))
    grep -q -E '^==[0-9]+==ERROR|^SUMMARY|deadly signal|Test unit written' "$log" || break
    echo "$t: a crash (see $log); restarting with ${left}s left" >&2
  done
  crashes=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' \) | wc -l)
  printf '%s\t%s\t%s\t%s\t%s\n' "$t" "$seconds" "$execs" "$crashes" "$(ls "$corpus" | wc -l)" >>"$summary"
done
column -t -s $'\t' "$summary"
