#!/usr/bin/env bash
# Installs what is needed, builds everything with the tests (Release, -march=native) and runs
# the whole test suite with CTest, then the libFuzzer targets for a short budget (deploy/fuzz.sh).
# This is what CI runs (.ci/run).
#   bash deploy/test.sh           Release build, every test, fuzzing QS_FUZZ_SECONDS (10) per target
#   bash deploy/test.sh --asan    the same tests built with ASan + UBSan (build/asan; slow: see
#                                 docs/reliability.md), with tests/sanitizer.supp for third parties
set -euo pipefail
cd "$(dirname "$0")/.."

# CTest counts a skipped test but does not show its output: one line per skipped test, with the
# reason its GTEST_SKIP gave (the line after "Skipped" in CTest's log of the last run).
print_skip_reasons() {
  local log="$1/Testing/Temporary/LastTest.log"
  [[ -f "$log" ]] || return 0
  awk '/^[0-9]+\/[0-9]+ Test: / { name = $3 }
       /: Skipped$/ { getline reason; printf "skipped: %s: %s\n", name, reason }' "$log"
}
bash deploy/setup.sh
if [[ "${1:-}" == "--asan" ]]; then
  cmake --preset asan -DBUILD_TESTING=ON
  cmake --build --preset asan -j"$(nproc)"
  # Leaks: Cyclone's and OpenMP's runtime state that lives until exit is suppressed by name only.
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
  export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer.supp:print_suppressions=0"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  ctest --preset asan --timeout 1500
  print_skip_reasons build/asan
  exit 0
fi
cmake --preset release -DBUILD_TESTING=ON
cmake --build --preset release -j"$(nproc)"
ctest --preset release
print_skip_reasons build/release
bash deploy/fuzz.sh "${QS_FUZZ_SECONDS:-10}"
