// Strict JSON section reader: every key must be known, present and in range; errors name the
// key (dotted path) and the source file.
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "tandem/helicopter/params.hpp"

namespace tandem::helicopter::detail {

class Section {
 public:
  Section(const nlohmann::json& j, std::string path, std::string source)
      : j_(j), path_(std::move(path)), source_(std::move(source)) {
    if (!j_.is_object()) fail(path_.empty() ? "(document)" : path_, "must be a JSON object");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ParamError(source_ + ": key '" + key + "' " + what);
  }
  std::string full(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const nlohmann::json& raw(const std::string& key) {
    seen_.insert(key);
    auto it = j_.find(key);
    if (it == j_.end()) fail(full(key), "is missing");
    return *it;
  }

  double number(const std::string& key, double lo, double hi) {
    const nlohmann::json& v = raw(key);
    if (!v.is_number()) fail(full(key), "must be a number");
    return check(key, v.get<double>(), lo, hi);
  }
  double check(const std::string& key, double x, double lo, double hi) const {
    if (!std::isfinite(x) || x < lo || x > hi) {
      std::ostringstream os;
      os.precision(10);
      os << "value " << x << " out of range [" << lo << ", " << hi << "]";
      fail(full(key), os.str());
    }
    return x;
  }
  int integer(const std::string& key, int lo, int hi) {
    const nlohmann::json& v = raw(key);
    if (!v.is_number_integer()) fail(full(key), "must be an integer");
    return static_cast<int>(check(key, v.get<double>(), lo, hi));
  }
  bool boolean(const std::string& key) {
    const nlohmann::json& v = raw(key);
    if (!v.is_boolean()) fail(full(key), "must be true or false");
    return v.get<bool>();
  }
  std::string string(const std::string& key) {
    const nlohmann::json& v = raw(key);
    if (!v.is_string()) fail(full(key), "must be a string");
    return v.get<std::string>();
  }
  Section section(const std::string& key) { return Section(raw(key), full(key), source_); }

  /// Call after reading: any key not read is unknown.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (!seen_.count(it.key())) fail(full(it.key()), "is unknown");
    }
  }
  const std::string& source() const { return source_; }

 private:
  const nlohmann::json& j_;
  std::string path_;
  std::string source_;
  std::set<std::string> seen_;
};

}  // namespace tandem::helicopter::detail
