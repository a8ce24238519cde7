#!/usr/bin/env bash
# The main job on a local default: installs what is needed, builds (Release, -march=native),
# then generates a world of each scenario, flies one random episode in each and writes pictures
# to runs/demo/<scenario>/. Extra arguments go to qs-render (e.g. --seed 7).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
cmake --preset release -DBUILD_TESTING=OFF >/dev/null
cmake --build --preset release -j"$(nproc)" --target qs-render
build/release/bin/qs-render --out runs/demo "$@"
echo "pictures in runs/demo/"
