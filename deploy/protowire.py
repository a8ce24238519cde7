"""The protobuf wire format, as far as the deploy scripts need it (standard library only): they
read and rewrite our messages' top-level fields without the protobuf module."""


def varint(buf, i):
    """The varint at buf[i:] and the index after it."""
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


def encode_varint(v):
    out = bytearray()
    while True:
        b = v & 0x7F
        v >>= 7
        if not v:
            out.append(b)
            return bytes(out)
        out.append(b | 0x80)


def fields(buf):
    """(field number, wire type, value, raw bytes of the whole field) of each top-level field;
    value is the integer of a varint and the payload bytes of the other wire types."""
    i = 0
    while i < len(buf):
        start = i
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
            raise ValueError(f"wire type {wire} at byte {start}")
        if i > len(buf):
            raise ValueError("truncated field")
        yield number, wire, value, buf[start:i]
