#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, -fsanitize=fuzzer,address,undefined) in build-fuzz/ and runs
# each one in turn, single process, for the given number of seconds (default 600) over a copy of its
# seed corpus (test/Manifold_splines/fuzz/corpus/<harness>/, copied to build-fuzz/corpus/<harness>/),
# then prints executions, speed, coverage, corpus size and crashes per harness.
#   bash scripts/fuzz.sh [seconds] [harness...]     harnesses: off ply obj stl field msp psp pipeline
# A crash stops its harness; the input is in build-fuzz/artifacts/<harness>/ (replay it with
# `build-fuzz/bin/fuzz_<harness> FILE`), the log in build-fuzz/logs/<harness>.log.
# FUZZ_NO_BUILD=1 skips the build; FUZZ_BIN=DIR runs the fuzzers found in DIR (default build-fuzz/bin).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(off ply obj stl field msp psp pipeline)

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install -y clang libclang-rt-14-dev)" >&2; exit 1; }
B=build-fuzz
if [ "${FUZZ_NO_BUILD:-0}" != 1 ]; then
  cmake -S . -B "$B" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DMANIFOLD_SPLINES_BUILD_FUZZERS=ON -DMANIFOLD_SPLINES_BUILD_TESTS=OFF -DMANIFOLD_SPLINES_BUILD_EXAMPLES=OFF \
    -DMANIFOLD_SPLINES_BUILD_TOOLS=OFF -DMANIFOLD_SPLINES_BUILD_BENCHMARKS=OFF >/dev/null
  # -j1: the machine is shared
  cmake --build "$B" -j1 --target $(printf 'fuzz_%s ' "${harnesses[@]}")
fi
bin=${FUZZ_BIN:-$B/bin}

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:suppressions=$PWD/test/Manifold_splines/fuzz/ubsan_suppressions.txt}
mkdir -p "$B/logs"
summary=()
for h in "${harnesses[@]}"; do
  corpus="$B/corpus/$h"
  artifacts="$B/artifacts/$h/"
  mkdir -p "$corpus" "$artifacts"
  cp -n test/Manifold_splines/fuzz/corpus/"$h"/* "$corpus"/ 2>/dev/null || true
  timeout=10
  [ "$h" = pipeline ] && timeout=60
  log="$B/logs/$h.log"
  echo "== fuzz_$h: ${seconds} s (log $log)"
  set +e
  "$bin/fuzz_$h" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2048 -malloc_limit_mb=512 \
    -print_final_stats=1 -artifact_prefix="$artifacts" "$corpus" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  speed=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  added=$(grep -o 'stat::new_units_added: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  cov0=$(grep -m1 -o 'INITED cov: [0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  cov1=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo "?")
  crashes=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' \) | wc -l)
  slow=$(find "$artifacts" -type f -name 'slow-unit-*' | wc -l)
  size=$(find "$corpus" -type f | wc -l)
  line="fuzz_$h: exit $rc, ${execs} executions, ${speed} exec/s, coverage ${cov0} -> ${cov1} edges, ${added} new units, corpus ${size} files, crash/timeout/oom/leak artifacts ${crashes}, slow units (> 10 s) ${slow}"
  echo "$line"
  summary+=("$line")
  if [ "$rc" -ne 0 ]; then grep -m5 -E 'ERROR|SUMMARY|runtime error|Test unit written' "$log" || true; fi
done
echo "== summary"
printf '%s\n' "${summary[@]}"
