"""The bounds check before the generated Python decoders (docs/lcm.md): one message's bytes walked by the
layout that lcmtypes/lcm_schema.py generates from lcmtypes/*.lcm (build/lcmtypes/python/ks_lcm_schema.py),
with the rules and messages of host/gateway/lcm_bounds.cpp. lcm-gen's Python decoder reads past a string
length that is too long, takes a negative count as none and ignores trailing bytes: a message it
decodes can still be garbage.
"""
import struct

SIZE = {"int8_t": 1, "int16_t": 2, "int32_t": 4, "int64_t": 8, "float": 4, "double": 8, "boolean": 1, "byte": 1,
        "string": 4}  # of a string, its int32 length (string() checks the rest)
INTEGER = {"int8_t": ">b", "int16_t": ">h", "int32_t": ">i", "int64_t": ">q"}


class Refused(Exception):
    pass


def plural(n):
    return "" if n == 1 else "s"


def check(schema, name, data):
    """None when data is exactly one message of type name (a key of schema), else why not, e.g.
    "source (byte 20): string length -2147483648, 0 bytes left (a length counts the NUL: 1 or more)"."""
    t = schema[name]
    if len(data) < 8:
        return f"{len(data)} byte{plural(len(data))}, fewer than a type hash (8)"
    h = int.from_bytes(data[:8], "big")
    if h != t["fingerprint"]:
        known = [n for n, s in schema.items() if s["fingerprint"] == h]
        return (f"type hash 0x{h:016x}, not {name}'s 0x{t['fingerprint']:016x}" +
                (f" (the bytes are a {known[0]})" if known else ""))
    try:
        end = walk(schema, t, data, 8, "")
    except Refused as e:
        return str(e)
    if end != len(data):
        return f"{len(data) - end} byte{plural(len(data) - end)} after the end of the {name} (byte {end})"
    return None


def walk(schema, t, data, pos, path):
    """The byte after the struct t that starts at pos; Refused at the first length or count that does not fit."""
    values = {}  # the integer fields read so far: array counts
    for field, typ, dims in t["fields"]:
        at, count, counts = path + field, 1, ""
        for d in dims:
            n = d if isinstance(d, int) else values[d]
            if not isinstance(d, int):
                counts += f"{d} = {n}: "
                if n < 0:
                    raise Refused(f"{at} (byte {pos}): count {d} = {n} is negative")
            count *= n
        left = len(data) - pos
        size = SIZE[typ] if typ in SIZE else schema[typ]["min_size"]
        if not dims and left < size:
            raise Refused(f"{at} (byte {pos}): needs {size} byte{plural(size)}, {left} left")
        if count > left // size:
            raise Refused(f"{at} (byte {pos}): {counts}{count} values need at least {size} byte{plural(size)} each, "
                          f"{left} left")
        if typ == "string":
            for i in range(count):
                pos = string(data, pos, f"{at}[{i}]" if dims else at)
        elif typ not in SIZE:
            for i in range(count):
                pos = walk(schema, schema[typ], data, pos, (f"{at}[{i}]" if dims else at) + ".")
        else:
            if not dims and typ in INTEGER:
                values[field] = struct.unpack_from(INTEGER[typ], data, pos)[0]
            pos += count * size
    return pos


def string(data, pos, at):
    start, left = pos, len(data) - pos
    if left < 4:
        raise Refused(f"{at} (byte {start}): no room for the string's length, {left} byte{plural(left)} left")
    n = struct.unpack_from(">i", data, pos)[0]
    pos, left = pos + 4, left - 4
    if n < 1 or n > left:
        raise Refused(f"{at} (byte {start}): string length {n}, {left} byte{plural(left)} left "
                      "(a length counts the NUL: 1 or more)")
    if data[pos + n - 1] != 0:
        raise Refused(f"{at} (byte {start}): the string of {n} byte{plural(n)} does not end in a NUL")
    nul = data.find(b"\0", pos, pos + n - 1)
    if nul >= 0:
        raise Refused(f"{at} (byte {start}): a NUL inside the string, at its byte {nul - pos}")
    return pos + n
