#!/usr/bin/env bash
# Installs what is needed, builds everything with the tests (Release, -march=native) and runs
# the whole test suite with CTest. This is what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
cmake --preset release -DBUILD_TESTING=ON
cmake --build --preset release -j"$(nproc)"
ctest --preset release
