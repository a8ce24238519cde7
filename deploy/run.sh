#!/usr/bin/env bash
# The main job on a local default: installs what is needed, builds (Release, -march=native),
# trains the thesis's policy on the single-room scenario with one learner and one actor per
# spare core over loopback DDS for a short first budget (4 PPO updates, a few minutes), and
# writes pictures of a world of each scenario to runs/demo/. Extra arguments go to qs-train
# (e.g. --steps 2000000 for a real run, --config deploy/configs/multi-room.pbtxt).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
cmake --preset release -DBUILD_TESTING=OFF >/dev/null
cmake --build --preset release -j"$(nproc)" --target qs-train qs-learner qs-actor qs-monitor qs-render qs-eval
build/release/bin/qs-render --out runs/demo >/dev/null
echo "pictures of each scenario in runs/demo/"
build/release/bin/qs-train --config deploy/configs/single-room.pbtxt "$@"
