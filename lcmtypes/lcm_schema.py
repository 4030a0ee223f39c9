#!/usr/bin/python3
"""The layout of the kinsync LCM messages, read from lcmtypes/*.lcm the way lcm-gen reads them, for the
bounds checks that run before the generated decoders (docs/lcm.md): every field in order, its type and
array dimensions (a number, or an earlier integer field holding the count), each type's fingerprint
(LCM's type hash, computed as lcm-gen does: the tests compare it to the generated code's) and the
fewest bytes one encoded value takes.

usage: lcm_schema.py [--cpp OUT.hpp] [--py OUT.py] FILE.lcm...
  --cpp  a C++ header of constexpr tables for host/gateway/lcm_bounds.hpp
  --py   a Python module SCHEMA = {type: {...}} for tools/report/lcm_bounds.py
Exit 2 with FILE:LINE: what, for a definition this reader does not take (it knows the subset of the
LCM language kinsync uses: package, structs of primitive and struct members, arrays, constants).
"""
import argparse
import re
import sys

PRIMITIVE_SIZE = {"int8_t": 1, "int16_t": 2, "int32_t": 4, "int64_t": 8, "float": 4, "double": 8,
                  "boolean": 1, "byte": 1, "string": 5}  # string: its int32 length and the NUL at least
INTEGER = ("int8_t", "int16_t", "int32_t", "int64_t")
CPP_KIND = {"int8_t": "Int8", "int16_t": "Int16", "int32_t": "Int32", "int64_t": "Int64", "float": "Float",
            "double": "Double", "boolean": "Boolean", "byte": "Byte", "string": "String"}
MAX_DIMS = 4     # lcm_bounds.hpp's kMaxDims
MAX_FIELDS = 64  # lcm_bounds.hpp's kMaxFields
TOKEN = re.compile(r"\s+|//[^\n]*|/\*.*?\*/|/\*|[A-Za-z_][A-Za-z0-9_.]*|-?[0-9][0-9A-Za-z_.+-]*|\"[^\"\n]*\"|.", re.S)


class SchemaError(Exception):
    pass


def tokens(path, text):
    """(text, line) of every token, comments and blanks left out."""
    out, line = [], 1
    for m in TOKEN.finditer(text):
        t = m.group(0)
        if t == "/*":
            raise SchemaError(f"{path}:{line}: a /* comment is not closed")
        if not (t.isspace() or t.startswith("//") or t.startswith("/*")):
            out.append((t, line))
        line += t.count("\n")
    return out


class Reader:
    def __init__(self, path, text):
        self.path, self.toks, self.i = path, tokens(path, text), 0

    def peek(self):
        return self.toks[self.i][0] if self.i < len(self.toks) else None

    def take(self, want=None, what=None):
        if self.i >= len(self.toks):
            raise SchemaError(f"{self.path}:{self.line()}: the file ends where {what or repr(want)} was expected")
        t, line = self.toks[self.i]
        if want is not None and t != want:
            raise SchemaError(f"{self.path}:{line}: expected {what or repr(want)}, found '{t}'")
        self.i += 1
        return t

    def ident(self, what):
        t = self.take(what=what)
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", t):
            raise SchemaError(f"{self.path}:{self.line()}: expected {what}, found '{t}'")
        return t

    def line(self):
        return self.toks[self.i - 1][1] if self.i else 1


def read_file(path):
    """[(struct name, [(field, type, [dim])], line)] of one .lcm file; a dim is an int or a field name."""
    with open(path) as f:
        r = Reader(path, f.read())
    package, structs = None, []
    while r.peek() is not None:
        t = r.take(what="package or struct")
        if t == "package" and package is None and not structs:
            package = r.ident("a package name")
            r.take(";")
        elif t == "struct":
            structs.append(read_struct(r, package))
        else:
            raise SchemaError(f"{path}:{r.line()}: expected a struct, found '{t}' (this reader knows package and struct)")
    return structs


def read_struct(r, package):
    name, line, fields = r.ident("a struct name"), r.line(), []
    r.take("{")
    while r.peek() != "}":
        if r.peek() == "const":  # constants are not encoded: only skipped
            while r.take(what="';' after the constant") != ";":
                pass
            continue
        typ = r.take(what="a field type")
        if package and typ.startswith(package + "."):
            typ = typ[len(package) + 1:]
        while True:
            field, dims = r.ident("a field name"), []
            while r.peek() == "[":
                r.take("[")
                d = r.take(what="an array size")
                dims.append(int(d, 16) if d.startswith("0x") and re.fullmatch(r"0x[0-9A-Fa-f]+", d)
                            else int(d) if d.isdigit() else d)
                r.take("]")
            fields.append((field, typ, dims, r.line()))
            if r.peek() != ",":
                break
            r.take(",")
        r.take(";", "';' after the field")
    r.take("}")
    return name, fields, line


def hash_update(v, c):
    v = ((v << 8) ^ (v >> 55)) + c
    v &= (1 << 64) - 1
    return v - (1 << 64) if v >= 1 << 63 else v


def hash_string(v, s):
    v = hash_update(v, len(s))
    for ch in s.encode():
        v = hash_update(v, ch - 256 if ch > 127 else ch)
    return v


def base_hash(fields):
    """lcm-gen's hash of one struct: field names, primitive type names, dimensions (not the struct's name)."""
    v = 0x12345678
    for name, typ, dims, _ in fields:
        v = hash_string(v, name)
        if typ in PRIMITIVE_SIZE:
            v = hash_string(v, typ)
        v = hash_update(v, len(dims))
        for d in dims:
            v = hash_update(v, 0 if isinstance(d, int) else 1)
            v = hash_string(v, str(d))
    return v & ((1 << 64) - 1)


def read(paths):
    """{type: {"fields": [(name, type, dims)], "fingerprint", "min_size", "file"}} of every struct."""
    raw = {}
    for p in paths:
        for name, fields, line in read_file(p):
            if name in raw:
                raise SchemaError(f"{p}:{line}: struct {name} is also defined in {raw[name][1]}")
            raw[name] = (fields, p, line)
    for name, (fields, p, line) in raw.items():
        check_fields(name, fields, p, raw)
    schema = {}

    def fingerprint(name, parents):
        if name in parents:
            return 0
        h = base_hash(raw[name][0])
        for _, typ, _, _ in raw[name][0]:
            if typ not in PRIMITIVE_SIZE:
                h = (h + fingerprint(typ, parents + [name])) & ((1 << 64) - 1)
        return ((h << 1) & ((1 << 64) - 1)) + (h >> 63)

    def min_size(name, parents):
        fields, p, line = raw[name]
        if name in parents:
            raise SchemaError(f"{p}:{line}: struct {name} contains itself (through {' -> '.join(parents)})")
        n = 0
        for _, typ, dims, _ in fields:
            count = 1
            for d in dims:
                count *= d if isinstance(d, int) else 0
            n += count * (PRIMITIVE_SIZE[typ] if typ in PRIMITIVE_SIZE else min_size(typ, parents + [name]))
        return n

    for name, (fields, p, line) in raw.items():
        size = min_size(name, [])
        if size == 0:
            raise SchemaError(f"{p}:{line}: struct {name} can encode to no bytes at all (the bounds check needs >= 1)")
        schema[name] = {"fields": [(f, t, d) for f, t, d, _ in fields], "fingerprint": fingerprint(name, []),
                        "min_size": size, "file": p}
    return schema


def check_fields(name, fields, path, raw):
    if not fields:
        raise SchemaError(f"{path}: struct {name} has no fields")
    if len(fields) > MAX_FIELDS:
        raise SchemaError(f"{path}: struct {name} has {len(fields)} fields, the bounds check takes {MAX_FIELDS}")
    seen = {}
    for field, typ, dims, line in fields:
        where = f"{path}:{line}: {name}.{field}"
        if field in seen:
            raise SchemaError(f"{where}: a second field of that name")
        if typ not in PRIMITIVE_SIZE and typ not in raw:
            raise SchemaError(f"{where}: unknown type '{typ}' (primitive types: {' '.join(PRIMITIVE_SIZE)})")
        if len(dims) > MAX_DIMS:
            raise SchemaError(f"{where}: {len(dims)} array dimensions, the bounds check takes {MAX_DIMS}")
        for d in dims:
            if isinstance(d, int):
                continue
            if d not in seen or seen[d][0] not in INTEGER or seen[d][1]:
                raise SchemaError(f"{where}: array size '{d}' is not an earlier integer field of {name}")
        seen[field] = (typ, dims)


def cpp(schema):
    out = ["// Generated from lcmtypes/*.lcm by lcmtypes/lcm_schema.py: the layout of every kinsync LCM message",
           "// for the bounds check of host/gateway/lcm_bounds.hpp. Do not edit.", "#pragma once", "",
           '#include "lcm_bounds.hpp"', "", "namespace ks::lcm_schema {", ""]
    emitted = []

    def emit(name):
        if name in emitted:
            return
        s = schema[name]
        for _, typ, _ in s["fields"]:
            if typ not in PRIMITIVE_SIZE:
                emit(typ)
        index = {f: i for i, (f, _, _) in enumerate(s["fields"])}
        out.append(f"inline constexpr lcmb::Field fields_{name}[] = {{")
        for field, typ, dims in s["fields"]:
            kind = CPP_KIND.get(typ, "Struct")
            sub = f"&type_{typ}" if typ not in PRIMITIVE_SIZE else "nullptr"
            ds = ", ".join(f"{{{d}, -1}}" if isinstance(d, int) else f"{{0, {index[d]}}}" for d in dims)
            out.append(f'    {{"{field}", lcmb::Kind::{kind}, {sub}, {len(dims)}, {{{ds}}}}},')
        out.append("};")
        out.append(f'inline constexpr lcmb::Type type_{name} = {{"{name}", 0x{s["fingerprint"]:016x}ull, fields_{name}, '
                   f'{len(s["fields"])}, {s["min_size"]}}};')
        out.append("")
        emitted.append(name)

    for name in sorted(schema):
        emit(name)
    out.append("inline constexpr const lcmb::Type *kTypes[] = {" + ", ".join(f"&type_{n}" for n in emitted) + "};")
    out += ["", "}  // namespace ks::lcm_schema", ""]
    return "\n".join(out)


def py(schema):
    body = {n: {"fingerprint": s["fingerprint"], "min_size": s["min_size"], "fields": s["fields"]} for n, s in schema.items()}
    return ('"""Generated from lcmtypes/*.lcm by lcmtypes/lcm_schema.py: the layout of every kinsync LCM message\n'
            'for tools/report/lcm_bounds.py. Do not edit."""\n'
            f"SCHEMA = {body!r}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cpp")
    ap.add_argument("--py")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    try:
        schema = read(a.files)
    except (SchemaError, OSError) as e:
        print(f"lcm_schema: {e}", file=sys.stderr)
        sys.exit(2)
    for path, text in ((a.cpp, cpp), (a.py, py)):
        if path:
            with open(path, "w") as f:
                f.write(text(schema))


if __name__ == "__main__":
    main()
