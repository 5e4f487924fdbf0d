// Strict reading of JSON configuration (scenarios, deployments, core parameters): every value is read through
// a JsonReader that knows its file and JSON path, every key must be known, and every error
// names the file and the path, e.g.
//   scenarios/figure-eight.json: $.wind.windows[0].t_end_s: expected a number, got "120"
#pragma once
#include <cmath>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace tandem::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads a JSON file; a missing file or a syntax error names the file (and the byte offset).
inline nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return nlohmann::json::parse(buffer.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(path + ": invalid JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    // Well-formed text the parser still refuses: a number beyond double's range (1e400).
    throw ConfigError(path + ": invalid JSON: " + e.what());
  }
}

/// Runs `load` and rethrows a ConfigError as `Error` with the same message: the core loaders read
/// through JsonReader but keep the exception type their public headers document.
template <class Error, class Load>
auto rethrow_as(Load&& load) {
  try {
    return load();
  } catch (const ConfigError& e) {
    throw Error(e.what());
  }
}

class JsonReader {
 public:
  JsonReader(const nlohmann::json& value, std::string file, std::string path = "$")
      : value_(value), file_(std::move(file)), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& what) const { throw ConfigError(file_ + ": " + path_ + ": " + what); }
  [[noreturn]] void fail_key(const std::string& key, const std::string& what) const {
    throw ConfigError(file_ + ": " + path_ + "." + key + ": " + what);
  }

  const nlohmann::json& json() const { return value_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  bool has(const std::string& key) const {
    expect_object();
    return value_.contains(key);
  }

  /// A child object or array, marking `key` as known.
  JsonReader child(const std::string& key) {
    expect_object();
    seen_.insert(key);
    if (!value_.contains(key)) fail_key(key, "missing");
    return JsonReader(value_.at(key), file_, path_ + "." + key);
  }
  JsonReader element(std::size_t i) const {
    return JsonReader(value_.at(i), file_, path_ + "[" + std::to_string(i) + "]");
  }
  std::size_t array_size() const {
    if (!value_.is_array()) fail("expected an array, got " + type_of(value_));
    return value_.size();
  }

  double number(const std::string& key) { return number_value(take(key), key); }
  double number(const std::string& key, double fallback) { return has_mark(key) ? number(key) : fallback; }
  /// A number in [lo, hi].
  double number_in(const std::string& key, double lo, double hi) { return check_in(key, number(key), lo, hi); }
  double number_in(const std::string& key, double lo, double hi, double fallback) {
    return has_mark(key) ? number_in(key, lo, hi) : fallback;
  }
  /// A number > lo (an open bound, e.g. a mass or a length that must be positive).
  double number_above(const std::string& key, double lo) {
    const double v = number(key);
    if (!(v > lo)) fail_key(key, "value " + nlohmann::json(v).dump() + " is not > " + nlohmann::json(lo).dump());
    return v;
  }
  /// A number >= lo, unbounded above.
  double number_at_least(const std::string& key, double lo) {
    const double v = number(key);
    if (!(v >= lo)) fail_key(key, "value " + nlohmann::json(v).dump() + " is not >= " + nlohmann::json(lo).dump());
    return v;
  }
  /// This reader's own value as a number in [lo, hi] (an array element, see element()).
  double as_number_in(double lo, double hi) const { return check_in("", number_value(value_, ""), lo, hi); }
  int64_t integer(const std::string& key) {
    const auto& v = take(key);
    if (!v.is_number_integer()) fail_key(key, "expected an integer, got " + describe(v));
    return v.get<int64_t>();
  }
  int64_t integer(const std::string& key, int64_t fallback) { return has_mark(key) ? integer(key) : fallback; }
  int64_t integer_in(const std::string& key, int64_t lo, int64_t hi) {
    const int64_t v = integer(key);
    if (v < lo || v > hi)
      fail_key(key, "value " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  std::string string(const std::string& key) {
    const auto& v = take(key);
    if (!v.is_string()) fail_key(key, "expected a string, got " + describe(v));
    return v.get<std::string>();
  }
  std::string string(const std::string& key, const std::string& fallback) {
    return has_mark(key) ? string(key) : fallback;
  }
  std::string one_of(const std::string& key, const std::vector<std::string>& allowed) {
    return check_one_of(key, string(key), allowed);
  }
  std::string one_of(const std::string& key, const std::vector<std::string>& allowed, const std::string& fallback) {
    return has_mark(key) ? one_of(key, allowed) : fallback;
  }
  bool boolean(const std::string& key) {
    const auto& v = take(key);
    if (!v.is_boolean()) fail_key(key, "expected true or false, got " + describe(v));
    return v.get<bool>();
  }
  bool boolean(const std::string& key, bool fallback) { return has_mark(key) ? boolean(key) : fallback; }
  /// A fixed-length array of numbers.
  std::vector<double> numbers(const std::string& key, std::size_t n) {
    const auto& v = take(key);
    if (!v.is_array() || v.size() != n)
      fail_key(key, "expected an array of " + std::to_string(n) + " numbers, got " + describe(v));
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(number_value(v[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::vector<std::string> strings(const std::string& key) {
    const auto& v = take(key);
    if (!v.is_array()) fail_key(key, "expected an array of strings, got " + describe(v));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string()) fail_key(key + "[" + std::to_string(i) + "]", "expected a string, got " + describe(v[i]));
      out.push_back(v[i].get<std::string>());
    }
    return out;
  }
  /// Marks a key as known without reading it (it is handed to another loader).
  const nlohmann::json& raw(const std::string& key) { return take(key); }
  void ignore(const std::string& key) { seen_.insert(key); }
  /// Declares every key the object may hold and fails now on any other, before anything is read:
  /// a misspelt key is then reported as unknown, not its correct spelling as missing.
  void known_keys(const std::vector<std::string>& keys) {
    for (const auto& k : keys) ignore(k);
    done();
  }

  /// Fails if the object has a key nobody read: a typo must not pass silently.
  void done() const {
    expect_object();
    for (const auto& [k, v] : value_.items()) {
      if (!seen_.count(k)) fail_key(k, "unknown key");
    }
  }

  static std::string type_of(const nlohmann::json& v) { return v.type_name(); }
  static std::string describe(const nlohmann::json& v) {
    std::string d = v.dump();
    if (d.size() > 40) d = d.substr(0, 37) + "...";
    return std::string(v.type_name()) + " " + d;
  }

 private:
  void expect_object() const {
    if (!value_.is_object()) fail("expected an object, got " + describe(value_));
  }
  bool has_mark(const std::string& key) {
    expect_object();
    seen_.insert(key);
    return value_.contains(key);
  }
  const nlohmann::json& take(const std::string& key) {
    expect_object();
    seen_.insert(key);
    if (!value_.contains(key)) fail_key(key, "missing");
    return value_.at(key);
  }
  /// Fails at `key`, or at this reader's own path when `key` is empty.
  [[noreturn]] void fail_at(const std::string& key, const std::string& what) const {
    if (key.empty()) fail(what);
    fail_key(key, what);
  }
  double number_value(const nlohmann::json& v, const std::string& key) const {
    if (!v.is_number()) fail_at(key, "expected a number, got " + describe(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail_at(key, "expected a finite number");
    return d;
  }
  double check_in(const std::string& key, double v, double lo, double hi) const {
    if (!(v >= lo && v <= hi))
      fail_at(key, "value " + nlohmann::json(v).dump() + " is outside [" + nlohmann::json(lo).dump() + ", " +
                       nlohmann::json(hi).dump() + "]");
    return v;
  }
  std::string check_one_of(const std::string& key, const std::string& v, const std::vector<std::string>& allowed) {
    for (const auto& a : allowed)
      if (a == v) return v;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail_key(key, "'" + v + "' is not one of: " + list);
  }

  const nlohmann::json& value_;
  std::string file_;
  std::string path_;
  std::set<std::string> seen_;
};

}  // namespace tandem::config
