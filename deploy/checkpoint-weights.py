#!/usr/bin/env python3
"""Writes the policy weights held in a learner checkpoint as a weights file that qs-eval reads.

  deploy/checkpoint-weights.py runs/RUN/checkpoints/ckpt-000000000120.pb OUT.pb

A checkpoint (proto/checkpoint.proto) carries its PolicyWeights as field 1; this copies those
bytes, which are exactly a serialised PolicyWeights, without decoding anything else (no protobuf
module needed). Also prints the checkpoint's env steps and update count. Refuses a file that is
not a checkpoint.
"""
import sys


def varint(buf, i):
    shift = value = 0
    while True:
        if i >= len(buf):
            raise ValueError("truncated varint")
        b = buf[i]
        i += 1
        value |= (b & 0x7F) << shift
        if b < 0x80:
            return value, i
        shift += 7


def fields(buf):
    """(field number, wire type, value or bytes) of each top-level field."""
    i = 0
    while i < len(buf):
        key, i = varint(buf, i)
        number, wire = key >> 3, key & 7
        if wire == 0:
            value, i = varint(buf, i)
        elif wire == 1:
            value, i = buf[i:i + 8], i + 8
        elif wire == 2:
            n, i = varint(buf, i)
            value, i = buf[i:i + n], i + n
        elif wire == 5:
            value, i = buf[i:i + 4], i + 4
        else:
            raise ValueError(f"wire type {wire} at byte {i}")
        if i > len(buf):
            raise ValueError("truncated field")
        yield number, wire, value


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    src, dst = sys.argv[1], sys.argv[2]
    data = open(src, "rb").read()
    weights, info = None, {}
    try:
        for number, wire, value in fields(data):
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
