#!/usr/bin/env python3
"""Writes the small seed corpus of the fuzz targets (tests/fuzz/corpus/), one valid input per
target plus a few near misses, encoded by hand so that nothing but python3 is needed. Run it
again after changing the schemas or the shapes in the targets."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def varint(v):
    out = bytearray()
    while v >= 0x80:
        out.append((v & 0x7F) | 0x80)
        v >>= 7
    out.append(v)
    return bytes(out)


def key(field, wire):
    return varint(field << 3 | wire)


def vint(field, v):
    return key(field, 0) + varint(v & 0xFFFFFFFFFFFFFFFF)


def ld(field, data):
    return key(field, 2) + varint(len(data)) + data


def floats(field, values):
    return ld(field, b"".join(struct.pack("<f", v) for v in values))


def packed_varints(field, values):
    return ld(field, b"".join(varint(v) for v in values))


def zstd_rle_frame(n, byte=0):
    """A zstd frame (RFC 8878) of n copies of one byte: single segment, content size in the header,
    one RLE block, no checksum. 256 <= n < 65792 (the 2-byte content-size field)."""
    fhd = (1 << 6) | (1 << 5)  # FCS field 2 bytes, single segment
    block = 1 | (1 << 1) | (n << 3)  # last block, RLE, n bytes
    return b"\x28\xb5\x2f\xfd" + bytes([fhd]) + struct.pack("<H", n - 256) + struct.pack("<I", block)[:3] + bytes([byte])


def chunk(steps=4, image=36, vector=9, hidden=4, zstd=False):  # the shape envelope_fuzz.cpp checks against
    planes = steps * 3 * image * image
    obs = ld(11, zstd_rle_frame(planes)) + vint(25, 1) if zstd else ld(11, bytes(planes))
    return (ld(1, b"fuzz") + vint(6, steps) + vint(7, 3) + vint(8, image) + vint(9, vector) + vint(10, hidden)
            + obs + floats(12, [0.0] * steps * vector)
            + packed_varints(13, [1] + [0] * (steps - 1)) + packed_varints(15, [0, 1, 2, 5])
            + floats(16, [-1.0] * steps) + floats(17, [0.5] * steps) + floats(18, [0.1] * steps)
            + packed_varints(19, [0] * steps) + packed_varints(20, [0] * steps) + floats(21, [0.0] * steps)
            + key(22, 5) + struct.pack("<f", 0.25) + floats(23, [0.0] * hidden) + floats(24, [0.0] * hidden))


def envelope(payload, source=b"actor-0", kind=1):
    """XCDR1 little-endian (kind 1) or XCDR2 (kind 7) qs::Envelope."""
    body = struct.pack("<I", len(source) + 1) + source + b"\0"
    align = 8 if kind < 6 else 4
    body += bytes((-len(body)) % align) + struct.pack("<Q", 7) + struct.pack("<I", len(payload)) + payload
    return bytes([0, kind, 0, 0]) + body


def fnv1a(strings):
    h = 0xCBF29CE484222325
    for s in strings:
        for ch in s.encode():
            h = ((h ^ ch) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def weights():  # the layout weights_fuzz.cpp loads against
    tensors = [("conv.weight", [2, 3, 3, 1]), ("conv.bias", [2]), ("fc.weight", [4, 8])]
    out, offset = vint(1, 3), 0
    out += key(2, 1) + struct.pack("<Q", fnv1a(f"{n}[{','.join(map(str, s))}];" for n, s in tensors))
    for name, shape in tensors:
        out += ld(3, ld(1, name.encode()) + packed_varints(2, shape) + vint(3, offset))
        size = 1
        for d in shape:
            size *= d
        offset += size
    return out + floats(4, [0.125] * offset)


def crc32c(data):
    crc = 0xFFFFFFFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ (0x82F63B78 if crc & 1 else 0)
    return crc ^ 0xFFFFFFFF


def masked(crc):
    return ((((crc >> 15) | (crc << 17)) & 0xFFFFFFFF) + 0xA282EAD8) & 0xFFFFFFFF


def record(data):
    n = struct.pack("<Q", len(data))
    return n + struct.pack("<I", masked(crc32c(n))) + data + struct.pack("<I", masked(crc32c(data)))


def write(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


write("envelope", "chunk_xcdr1", envelope(chunk()))
write("envelope", "chunk_xcdr2", envelope(chunk(), kind=7))
write("envelope", "chunk_zstd", envelope(chunk(zstd=True)))
write("obs_payload", "rle_frame", zstd_rle_frame(4 * 3 * 36 * 36, 7))
write("obs_payload", "two_frames", zstd_rle_frame(4 * 3 * 36 * 18, 1) + zstd_rle_frame(4 * 3 * 36 * 18, 2))
write("envelope", "episode", envelope(ld(1, b"fuzz") + vint(7, 20) + ld(13, floats(1, [1.0]))))
write("weights", "valid", weights())
write("run_config", "tiny", b"ppo.seq_len=16\n" + open(os.path.join(HERE, "tiny.pbtxt"), "rb").read())
write("run_config", "bad_key", b"ppo.nope=1\nrun_id: \"x\"\n")
write("record", "two_records", record(chunk()) + record(b"\x0a\x04fuzz"))
write("record", "torn_tail", record(b"\x0a\x04fuzz") + record(b"abc")[:-2])
