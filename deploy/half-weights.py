#!/usr/bin/env python3
"""Writes a policy weights file with its parameters in IEEE half precision: half the bytes, for
the policies that ship in models/ (the repository's limit is 16 MB per policy).

  deploy/half-weights.py IN.pb OUT.pb

IN is a PolicyWeights file (proto/weights.proto) as the learner writes it, fp32 `parameters`
(field 4). OUT is the same message with those values rounded to fp16, to nearest with ties to
even, in `parameters_fp16` (field 5, little-endian) instead; every other field is copied as it
is. qs-eval, qs-learner --warm-start and every other reader take either form (LoadWeightsProto,
common/nn/weights_io.h). A value beyond fp16's range (|x| > 65504) is an error, not an infinity.
Evaluate the written file: it is a slightly different policy from IN (docs/results.md).
Standard library only.
"""
import os
import struct
import sys

from protowire import encode_varint, fields


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[3].strip())
    src, dst = sys.argv[1], sys.argv[2]
    data = open(src, "rb").read()
    kept, values, has_layout = [], None, False
    try:
        for number, wire, payload, raw in fields(data):
            if number == 4:
                if wire != 2 or len(payload) % 4:
                    raise ValueError("parameters are not packed fp32 values")
                values = struct.unpack(f"<{len(payload) // 4}f", payload)
            elif number == 5:
                sys.exit(f"half-weights.py: {src} already holds fp16 parameters")
            else:
                has_layout |= number == 3
                kept.append(raw)
    except ValueError as e:
        sys.exit(f"half-weights.py: {src} is not a policy weights file ({e})")
    if values is None or not has_layout:
        sys.exit(f"half-weights.py: {src} is not a policy weights file (no parameters or no layout)")
    try:
        half = struct.pack(f"<{len(values)}e", *values)  # round to nearest, ties to even
    except OverflowError:
        big = max(range(len(values)), key=lambda k: abs(values[k]))
        sys.exit(f"half-weights.py: parameter {big} is {values[big]!r}, beyond fp16's range (65504)")
    with open(dst + ".tmp", "wb") as f:
        f.write(b"".join(kept) + encode_varint((5 << 3) | 2) + encode_varint(len(half)) + half)
    os.replace(dst + ".tmp", dst)
    print(f"{dst}: {len(values)} parameters in fp16, {os.path.getsize(src)} -> {os.path.getsize(dst)} bytes")


if __name__ == "__main__":
    main()
