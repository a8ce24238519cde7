#!/usr/bin/env python3
"""Writes the policy weights held in a learner checkpoint as a weights file that qs-eval reads.

  deploy/checkpoint-weights.py runs/RUN/checkpoints/ckpt-000000000120.pb OUT.pb

A checkpoint (proto/checkpoint.proto) carries its PolicyWeights as field 1; this copies those
bytes, which are exactly a serialised PolicyWeights, without decoding anything else (no protobuf
module needed). Also prints the checkpoint's env steps and update count. Refuses a file that is
not a checkpoint.
"""
import sys

from protowire import fields


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    src, dst = sys.argv[1], sys.argv[2]
    data = open(src, "rb").read()
    weights, info = None, {}
    try:
        for number, wire, value, _ in fields(data):
            if number == 1 and wire == 2:
                weights = value
            elif number in (3, 4, 5) and wire == 0:
                info[{3: "policy_version", 4: "env_steps", 5: "update_count"}[number]] = value
    except ValueError as e:
        sys.exit(f"checkpoint-weights.py: {src} is not a checkpoint ({e})")
    if weights is None or "env_steps" not in info:
        sys.exit(f"checkpoint-weights.py: {src} is not a checkpoint (no weights or env steps)")
    with open(dst, "wb") as f:
        f.write(weights)
    print(f"{dst}: policy v{info.get('policy_version')}, update {info.get('update_count')}, "
          f"{info['env_steps']} env steps")


if __name__ == "__main__":
    main()
