// The bounds check that runs before lcm-gen's decoders, which trust every length field (a string length
// of INT32_MIN made one copy 2 GiB, issue 11). It walks the bytes of one message by the layout that
// lcmtypes/lcm_schema.py generates from lcmtypes/*.lcm (ks_lcm_schema.hpp under build/lcmtypes/cpp)
// and checks, before anything reads on, every string length and array count against the bytes left.
// docs/lcm.md lists the rules.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace ks::lcmb {

constexpr int kMaxDims = 4;     // lcm_schema.py refuses types with more
constexpr int kMaxFields = 64;  // per struct, likewise

enum class Kind : uint8_t { Int8, Int16, Int32, Int64, Float, Double, Boolean, Byte, String, Struct };

struct Type;

// One array dimension: a fixed size, or the value of the earlier integer field `var` of the same struct.
struct Dim {
    int32_t size;
    int16_t var;  // field index, -1 for a fixed size
};

struct Field {
    const char *name;
    Kind kind;
    const Type *sub;  // Kind::Struct: its type
    uint8_t ndim;
    Dim dim[kMaxDims];
};

struct Type {
    const char *name;
    uint64_t fingerprint;  // the type hash that opens every encoded message
    const Field *fields;
    uint16_t n_fields;
    uint32_t min_size;     // fewest bytes one value takes (without the hash), >= 1
};

// True when the len bytes at data are exactly one message of type t: t's fingerprint, then every field
// in order, with each string 1..(bytes left) long including its NUL (and no NUL before it), each array
// count >= 0 and small enough for the bytes left, nothing after the end. Else false, and *why (unless
// why is null: a refusal nobody reads costs no formatting) says what and where, "source (byte 20):
// string length -2147483648, 0 bytes left (...)"; a fingerprint of one of the n_known types in known
// is named.
bool check(const Type &t, const void *data, size_t len, std::string *why, const Type *const *known = nullptr,
           size_t n_known = 0);

}  // namespace ks::lcmb
