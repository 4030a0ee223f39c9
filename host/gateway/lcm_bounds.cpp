#include "lcm_bounds.hpp"

#include <cinttypes>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <limits>

namespace ks::lcmb {

namespace {

// Encoded bytes of one element; of a string, its int32 length (Walk::string checks the rest).
size_t element_size(const Field &f)
{
    switch (f.kind) {
    case Kind::Int16: return 2;
    case Kind::Int32:
    case Kind::Float:
    case Kind::String: return 4;
    case Kind::Int64:
    case Kind::Double: return 8;
    case Kind::Struct: return f.sub->min_size;
    default: return 1;
    }
}

// The n-byte big-endian signed integer at p.
int64_t read_be(const uint8_t *p, size_t n)
{
    uint64_t v = 0;
    for (size_t i = 0; i < n; i++) v = v << 8 | p[i];
    const unsigned unused = static_cast<unsigned>(64 - 8 * n);
    return static_cast<int64_t>(v << unused) >> unused;
}

const char *plural(uint64_t n) { return n == 1 ? "" : "s"; }

// Where the walk is, from the message down: field names and element indexes, for the messages only.
struct Path {
    const Path *up;
    const char *field;
    int64_t index;  // -1: the field itself, not one element
};

// "frames[2].id" into b (at most n bytes); returns its length.
size_t path_text(char *b, size_t n, const Path *p)
{
    size_t k = p->up ? path_text(b, n, p->up) : 0;
    const int w = p->index >= 0 ? std::snprintf(b + k, n - k, "%s%s[%" PRId64 "]", k ? "." : "", p->field, p->index)
                                : std::snprintf(b + k, n - k, "%s%s", k ? "." : "", p->field);
    k += static_cast<size_t>(w);
    return k < n ? k : n - 1;
}

class Walk {
public:
    Walk(const uint8_t *bytes, size_t len, std::string *why) : b_(bytes), len_(len), pos_(8), why_(why) {}
    bool fields(const Type &t, const Path *up);
    size_t pos() const { return pos_; }

private:
    bool field(const Type &t, const Field &f, const int64_t *values, int64_t &value, const Path &at);
    bool string(const Path &at);
    bool fail(const Path &at, size_t byte, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
    size_t left() const { return len_ - pos_; }

    const uint8_t *b_;
    size_t len_, pos_;
    std::string *why_;
};

// *why = "PATH (byte N): " and the formatted text.
bool Walk::fail(const Path &at, size_t byte, const char *fmt, ...)
{
    if (!why_) return false;
    char b[320];
    size_t k = path_text(b, 160, &at);
    k += static_cast<size_t>(std::snprintf(b + k, sizeof b - k, " (byte %zu): ", byte));
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(b + k, sizeof b - k, fmt, ap);
    va_end(ap);
    *why_ = b;
    return false;
}

bool Walk::fields(const Type &t, const Path *up)
{
    int64_t values[kMaxFields];  // the integer fields read so far: array counts
    for (uint16_t i = 0; i < t.n_fields; i++) {
        values[i] = 0;
        if (!field(t, t.fields[i], values, values[i], Path{up, t.fields[i].name, -1})) return false;
    }
    return true;
}

// "n_ees = 5000: " for the counts of f that come from fields.
std::string count_fields(const Type &t, const Field &f, const int64_t *values)
{
    std::string s;
    for (int d = 0; d < f.ndim; d++)
        if (f.dim[d].var >= 0) s += std::string(t.fields[f.dim[d].var].name) + " = " + std::to_string(values[f.dim[d].var]) + ": ";
    return s;
}

bool Walk::field(const Type &t, const Field &f, const int64_t *values, int64_t &value, const Path &at)
{
    int64_t count = 1;
    for (int d = 0; d < f.ndim; d++) {
        const Dim &dim = f.dim[d];
        const int64_t n = dim.var < 0 ? dim.size : values[dim.var];
        if (n < 0) return fail(at, pos_, "count %s = %" PRId64 " is negative", t.fields[dim.var].name, n);
        count = n != 0 && count > std::numeric_limits<int64_t>::max() / n ? std::numeric_limits<int64_t>::max() : count * n;
    }
    const size_t size = element_size(f);
    const bool array = f.ndim > 0;
    if (!array && left() < size) return fail(at, pos_, "needs %zu byte%s, %zu left", size, plural(size), left());
    if (static_cast<uint64_t>(count) > left() / size)
        return fail(at, pos_, "%s%" PRId64 " values need at least %zu byte%s each, %zu left",
                    count_fields(t, f, values).c_str(), count, size, plural(size), left());
    for (int64_t i = 0; f.kind == Kind::String && i < count; i++)
        if (!string(array ? Path{at.up, at.field, i} : at)) return false;
    for (int64_t i = 0; f.kind == Kind::Struct && i < count; i++) {
        const Path element = array ? Path{at.up, at.field, i} : at;
        if (!fields(*f.sub, &element)) return false;
    }
    if (f.kind == Kind::String || f.kind == Kind::Struct) return true;
    if (!array && f.kind <= Kind::Int64) value = read_be(b_ + pos_, size);
    pos_ += static_cast<size_t>(count) * size;
    return true;
}

bool Walk::string(const Path &at)
{
    const size_t start = pos_;
    if (left() < 4) return fail(at, start, "no room for the string's length, %zu byte%s left", left(), plural(left()));
    const int64_t n = read_be(b_ + pos_, 4);
    pos_ += 4;
    if (n < 1 || static_cast<uint64_t>(n) > left())
        return fail(at, start, "string length %" PRId64 ", %zu byte%s left (a length counts the NUL: 1 or more)", n,
                    left(), plural(left()));
    const uint8_t *s = b_ + pos_;
    if (s[n - 1] != 0)
        return fail(at, start, "the string of %" PRId64 " byte%s does not end in a NUL", n, plural(static_cast<uint64_t>(n)));
    if (const void *nul = std::memchr(s, 0, static_cast<size_t>(n - 1)))
        return fail(at, start, "a NUL inside the string, at its byte %td", static_cast<const uint8_t *>(nul) - s);
    pos_ += static_cast<size_t>(n);
    return true;
}

}  // namespace

bool check(const Type &t, const void *data, size_t len, std::string *why, const Type *const *known, size_t n_known)
{
    const auto *b = static_cast<const uint8_t *>(data);
    char text[200];
    if (!b || len < 8) {
        if (!why) return false;
        std::snprintf(text, sizeof text, "%zu byte%s, fewer than a type hash (8)", len, plural(len));
        *why = text;
        return false;
    }
    const auto hash = static_cast<uint64_t>(read_be(b, 8));
    if (hash != t.fingerprint) {
        if (!why) return false;
        const char *is = nullptr;
        for (size_t i = 0; i < n_known; i++)
            if (known[i]->fingerprint == hash) is = known[i]->name;
        std::snprintf(text, sizeof text, "type hash 0x%016" PRIx64 ", not %s's 0x%016" PRIx64 "%s%s%s", hash, t.name,
                      t.fingerprint, is ? " (the bytes are a " : "", is ? is : "", is ? ")" : "");
        *why = text;
        return false;
    }
    Walk w(b, len, why);
    if (!w.fields(t, nullptr)) return false;
    if (w.pos() != len) {
        if (!why) return false;
        std::snprintf(text, sizeof text, "%zu byte%s after the end of the %s (byte %zu)", len - w.pos(), plural(len - w.pos()),
                      t.name, w.pos());
        *why = text;
        return false;
    }
    return true;
}

}  // namespace ks::lcmb
