#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang, ASan + UBSan) in build/fuzz and runs each for
# SECONDS (default 20) from its checked-in seed corpus. Fails on any crash, leak, UBSan report,
# timeout or out-of-memory; the input that did it is left in build/fuzz/findings/<target>/.
#   bash deploy/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
jobs="${QS_FUZZ_JOBS:-2}"
cmake -S tests/fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/fuzz -j"$jobs"
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
status=0
for target in envelope weights run_config record obs_payload; do
  corpus="build/fuzz/corpus/$target"   # a working copy: what the run adds stays out of the repo
  findings="build/fuzz/findings/$target"
  mkdir -p "$corpus" "$findings"
  cp -n tests/fuzz/corpus/"$target"/* "$corpus"/ 2>/dev/null || true
  log="build/fuzz/$target.log"
  if build/fuzz/"${target}_fuzz" "$corpus" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=1024 \
       -malloc_limit_mb=512 -timeout=10 -print_final_stats=1 -artifact_prefix="$findings/" >"$log" 2>&1; then
    echo "$target: ok, $(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$') executions in ${seconds} s"
  else
    echo "$target: FAILED (see $log; inputs in $findings)"
    tail -n 30 "$log"
    status=1
  fi
done
exit "$status"
