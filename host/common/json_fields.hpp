// Strict reading of hand-written JSON files (nlohmann/json): every value is reached through a
// Field that knows its JSON path (ees[1].grasp.position), so every error names the file, the field
// and what is expected there. Objects reject unknown keys; duplicate keys are refused at parse time.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ks::jsonf {

// What every reader throws: "<file>: <path>: expected <what>, got <value>".
struct Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Reads every byte of a JSON file and parses it; throws Error for an unreadable file, one over 1 MiB,
// invalid JSON (with line and column; a NUL byte too), nesting deeper than 32 levels, a key given
// twice in one object, or a string or key with a control character.
nlohmann::json parse_file(const std::string &file);

class Object;

// One value of the document (or a missing one) and where it is.
class Field {
public:
    Field(const nlohmann::json *v, std::string path, const std::string &file) : v_(v), path_(std::move(path)), file_(file) {}

    const std::string &path() const { return path_; }
    // Throws "<file>: <path>: expected <expected>, got <value>" (or "missing; expected ...").
    [[noreturn]] void fail(const std::string &expected) const;
    // Same, with what was found described by the caller ("norm 4.7").
    [[noreturn]] void fail(const std::string &expected, const std::string &got) const;

    // A finite number (also finite as a float) that passes ok; expected describes both.
    double number(const std::string &expected, const std::function<bool(double)> &ok = {}) const;
    // An integer literal in [lo, hi].
    long integer(long lo, long hi, const std::string &expected) const;
    std::string string(const std::string &expected) const;
    bool boolean(const std::string &expected) const;
    // An array of n_min..n_max values (n_max < 0: no upper bound), as Fields.
    std::vector<Field> array(long n_min, long n_max, const std::string &expected) const;
    // An array of exactly 3 finite numbers.
    Eigen::Vector3d vec3(const std::string &expected) const;
    // An object whose keys are all among `keys` (an unknown key is an error, reported first).
    Object object(const std::string &expected, const std::vector<std::string> &keys) const;

private:
    std::string got() const;
    const nlohmann::json *v_;  // nullptr: the key is missing
    std::string path_;
    std::string file_;
};

// The keys of one object, checked against the keys the reader knows (Field::object).
class Object {
public:
    Object(const nlohmann::json &v, std::string path, const std::string &file) : v_(v), path_(std::move(path)), file_(file) {}
    // A required key (a missing one fails when read) and an optional one.
    Field req(const std::string &key) const;
    std::optional<Field> opt(const std::string &key) const;
    const std::string &path() const { return path_; }

private:
    std::string child(const std::string &key) const { return path_.empty() ? key : path_ + "." + key; }
    const nlohmann::json &v_;
    std::string path_;
    std::string file_;
};

}  // namespace ks::jsonf
