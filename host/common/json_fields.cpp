#include "json_fields.hpp"

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <set>

namespace ks::jsonf {

using nlohmann::json;

namespace {

constexpr size_t kMaxFileBytes = 1 << 20;  // a task file is a few kB
constexpr size_t kMaxDepth = 32;           // objects and arrays in each other (a task file has 5 levels)

// A control character (U+0000..U+001F, U+007F..U+009F) in UTF-8 text: "dual_arm_13\u0000junk" is
// dual_arm_13 to every C string, and a message printing it would be cut there.
bool has_control(const std::string &s)
{
    for (size_t i = 0; i < s.size(); i++) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c < 0x20 || c == 0x7f || (c == 0xc2 && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) <= 0x9f)) return true;
    }
    return false;
}

const char *const kNoControl = "text without control characters (U+0000..U+001F, U+007F..U+009F: remove them)";

// s as a JSON string with every control and non-ASCII character escaped, for a message.
std::string escaped(const std::string &s)
{
    std::string e = json(s).dump(-1, ' ', true);
    return e.size() > 80 ? e.substr(0, 77) + "..." : e;
}

// Tracks the path of the value being parsed, to name a key given twice in one object, a string with
// a control character and a number nlohmann refuses (overflow) while parsing.
class PathTracker {
public:
    explicit PathTracker(const std::string &file) : file_(file) {}
    bool event(json::parse_event_t ev, const json &parsed)
    {
        using E = json::parse_event_t;
        if (ev == E::object_start || ev == E::array_start || ev == E::value) begin_child();
        if (ev == E::value && parsed.is_string() && has_control(parsed.get_ref<const std::string &>()))
            fail(path(false), std::string("expected ") + kNoControl + ", got " + escaped(parsed.get<std::string>()));
        if ((ev == E::object_start || ev == E::array_start) && stack_.size() == kMaxDepth)
            fail(path(false), "nested deeper than " + std::to_string(kMaxDepth) + " levels (objects and arrays in each other); is it the right file?");
        if (ev == E::object_start || ev == E::array_start) stack_.push_back(Level{ev == E::array_start, -1, {}, {}});
        if (ev == E::object_end || ev == E::array_end) stack_.pop_back();
        if (ev == E::key) key(parsed.get<std::string>());
        return true;
    }
    // Path of the value being read now (pending: the next element of an array, not the last one), or
    // of its first `levels` levels.
    std::string path(bool pending, size_t levels = SIZE_MAX) const
    {
        std::string p;
        for (size_t k = 0; k < std::min(levels, stack_.size()); k++) {
            const Level &l = stack_[k];
            bool last = k + 1 == stack_.size();
            if (l.array) p += "[" + std::to_string(l.index + (pending && last ? 1 : 0)) + "]";
            else p += (p.empty() ? "" : ".") + l.key;
        }
        return p;
    }

private:
    struct Level {
        bool array = false;
        long index = -1;
        std::string key;
        std::set<std::string> keys;
    };
    void begin_child()
    {
        if (!stack_.empty() && stack_.back().array) stack_.back().index++;
    }
    void key(const std::string &k)
    {
        Level &top = stack_.back();
        if (has_control(k)) fail(path(false, stack_.size() - 1), std::string("expected keys of ") + kNoControl + ", got key " + escaped(k));
        top.key = k;
        if (!top.keys.insert(k).second) fail(path(false), "key given twice; expected each key once per object");
    }
    [[noreturn]] void fail(const std::string &at, const std::string &what) const
    {
        throw Error(file_ + ": " + (at.empty() ? "" : at + ": ") + what);
    }
    const std::string &file_;
    std::vector<Level> stack_;
};

// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
std::string plain(const json::exception &e)
{
    std::string what = e.what();
    size_t at = what.find("] ");
    return at == std::string::npos ? what : what.substr(at + 2);
}

bool float_finite(double x) { return std::isfinite(x) && std::fabs(x) <= FLT_MAX; }

// Every byte of file, at most kMaxFileBytes of them (/dev/zero would fill the memory).
std::string read_text(const std::string &file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file + ": cannot read: " + std::strerror(errno));
    std::string text(kMaxFileBytes + 1, '\0');
    errno = 0;
    in.read(&text[0], std::streamsize(text.size()));
    if (in.bad()) throw Error(file + ": cannot read: " + std::strerror(errno ? errno : EIO));  // a folder: EISDIR
    text.resize(size_t(in.gcount()));
    if (text.size() > kMaxFileBytes)
        throw Error(file + ": larger than " + std::to_string(kMaxFileBytes) + " bytes; expected a hand-written JSON file of a few kB (is it the right file?)");
    // nlohmann ends its input at a NUL: what followed would be ignored
    const size_t nul = text.find('\0');
    if (nul != std::string::npos) {
        const size_t bol = text.rfind('\n', nul);  // npos: the first line
        const long line = 1 + std::count(text.begin(), text.begin() + long(nul), '\n');
        const size_t column = nul - (bol == std::string::npos ? 0 : bol + 1) + 1;
        throw Error(file + ": not valid JSON: a NUL byte at line " + std::to_string(line) + ", column " + std::to_string(column) +
                    "; expected text (is it the right file?)");
    }
    return text;
}

}  // namespace

json parse_file(const std::string &file)
{
    const std::string text = read_text(file);
    auto paths = std::make_shared<PathTracker>(file);
    try {
        return json::parse(text, [paths](int, json::parse_event_t ev, json &v) { return paths->event(ev, v); });
    } catch (const json::parse_error &e) {
        throw Error(file + ": not valid JSON: " + plain(e));
    } catch (const json::out_of_range &e) {  // "number overflow parsing '1e999'"
        std::string m = plain(e);
        size_t q = m.find('\'');
        throw Error(file + ": " + paths->path(true) + ": expected a finite number, got " +
                    (q == std::string::npos ? m : m.substr(q)) + " (beyond the double range)");
    }
}

std::string Field::got() const
{
    const json &v = *v_;
    if (v.is_array()) return "an array of " + std::to_string(v.size()) + (v.size() == 1 ? " value" : " values");
    if (v.is_object()) return "an object";
    std::string s = v.dump();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    if (v.is_number_float() && !float_finite(v.get<double>())) s += " (beyond the float range)";
    return s;
}

void Field::fail(const std::string &expected) const
{
    if (!v_) throw Error(file_ + ": " + (path_.empty() ? "" : path_ + ": ") + "missing; expected " + expected);
    fail(expected, got());
}

void Field::fail(const std::string &expected, const std::string &got) const
{
    throw Error(file_ + ": " + (path_.empty() ? "" : path_ + ": ") + "expected " + expected + ", got " + got);
}

double Field::number(const std::string &expected, const std::function<bool(double)> &ok) const
{
    if (!v_ || !v_->is_number()) fail(expected);
    double x = v_->get<double>();
    // checked as given and as the float the planner will see (1e-50 is 0 there)
    if (!float_finite(x) || (ok && !(ok(x) && ok(static_cast<float>(x))))) fail(expected);
    return x;
}

long Field::integer(long lo, long hi, const std::string &expected) const
{
    if (!v_ || !v_->is_number_integer()) fail(expected);
    if (v_->is_number_unsigned() && v_->get<unsigned long>() > static_cast<unsigned long>(hi)) fail(expected);
    long n = v_->get<long>();
    if (n < lo || n > hi) fail(expected);
    return n;
}

std::string Field::string(const std::string &expected) const
{
    if (!v_ || !v_->is_string()) fail(expected);
    return v_->get<std::string>();
}

bool Field::boolean(const std::string &expected) const
{
    if (!v_ || !v_->is_boolean()) fail(expected);
    return v_->get<bool>();
}

std::vector<Field> Field::array(long n_min, long n_max, const std::string &expected) const
{
    if (!v_ || !v_->is_array()) fail(expected);
    long n = static_cast<long>(v_->size());
    if (n < n_min || (n_max >= 0 && n > n_max)) fail(expected);
    std::vector<Field> out;
    for (long i = 0; i < n; i++) out.emplace_back(&(*v_)[static_cast<size_t>(i)], path_ + "[" + std::to_string(i) + "]", file_);
    return out;
}

Eigen::Vector3d Field::vec3(const std::string &expected) const
{
    std::vector<Field> a = array(3, 3, expected);
    Eigen::Vector3d x;
    for (int k = 0; k < 3; k++) x[k] = a[static_cast<size_t>(k)].number("a finite number");
    return x;
}

Object Field::object(const std::string &expected, const std::vector<std::string> &keys) const
{
    if (!v_ || !v_->is_object()) fail(expected);
    for (auto it = v_->begin(); it != v_->end(); ++it) {
        if (std::find(keys.begin(), keys.end(), it.key()) != keys.end()) continue;
        std::string list;
        for (const std::string &k : keys) list += (list.empty() ? "" : ", ") + k;
        throw Error(file_ + ": " + (path_.empty() ? "" : path_ + ".") + it.key() + ": unknown key; expected one of " + list);
    }
    return Object(*v_, path_, file_);
}

Field Object::req(const std::string &key) const
{
    auto it = v_.find(key);
    return Field(it == v_.end() ? nullptr : &*it, child(key), file_);
}

std::optional<Field> Object::opt(const std::string &key) const
{
    auto it = v_.find(key);
    if (it == v_.end()) return std::nullopt;
    return Field(&*it, child(key), file_);
}

}  // namespace ks::jsonf
