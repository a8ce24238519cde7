#!/usr/bin/env bash
# The main job on a local default: installs what is needed, builds (Release, -march=native) the
# binaries the README names, writes pictures of a world of each scenario to runs/demo/, and trains
# the thesis's policy on the single-room scenario with one learner and one actor per spare core
# over loopback DDS for a short first budget (4 PPO updates, a few minutes). Extra arguments go to
# qs-train (e.g. --env-steps 2000000 for a real run, --config deploy/configs/multi-room.pbtxt).
# A second run gets a run folder of its own (qs-train names it and says so); --run NAME --resume
# continues an earlier one. At the end qs-train prints the run folder, the last window's figures
# and the commands that come next (TensorBoard, qs-eval).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
cmake --preset release -DBUILD_TESTING=OFF >/dev/null
cmake --build --preset release -j"$(nproc)" --target \
  qs-train qs-learner qs-actor qs-monitor qs-render qs-eval qs-bench qs-replay qs-export onboard_policy
build/release/bin/qs-render --out runs/demo >/dev/null
echo "pictures of each scenario in runs/demo/"
config=deploy/configs/single-room.pbtxt
for a in "$@"; do [[ "$a" == --config || "$a" == --config=* ]] && config=; done
exec build/release/bin/qs-train ${config:+--config "$config"} "$@"
