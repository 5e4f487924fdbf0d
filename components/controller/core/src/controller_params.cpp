// ControllerParams <-> JSON, with strict key checking; see controller_params.hpp.
#include "tandem/controller/controller_params.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace tandem::controller {

const char* combination_name(Combination c) {
  switch (c) {
    case Combination::kNested:
      return "nested";
    case Combination::kStrictAugmented:
      return "strict_augmented";
  }
  return "?";
}

namespace {

enum class Rule { kPositive, kNonNegative };

struct DoubleField {
  const char* group;
  const char* key;
  double& (*ref)(ControllerParams&);
  Rule rule;
};

struct IntField {
  const char* group;
  const char* key;
  int& (*ref)(ControllerParams&);
  int min, max;
  bool even;
};

#define TANDEM_DF(group, key, expr, rule) \
  DoubleField { group, key, [](ControllerParams& p) -> double& { return p.expr; }, Rule::rule }
#define TANDEM_IF(group, key, expr, lo, hi, even) \
  IntField { group, key, [](ControllerParams& p) -> int& { return p.expr; }, lo, hi, even }

// The one table of parameter keys: JSON layout, member, and range.
const DoubleField kDoubleFields[] = {
    TANDEM_DF("geometry", "cable_length_m", cable_length_m, kPositive),
    TANDEM_DF("task1_obstacles", "a_x", potential_a_x, kPositive),
    TANDEM_DF("task1_obstacles", "a_y", potential_a_y, kPositive),
    TANDEM_DF("task1_obstacles", "a_z", potential_a_z, kPositive),
    TANDEM_DF("task1_obstacles", "varsigma", varsigma, kPositive),
    TANDEM_DF("task1_obstacles", "k_V", k_V, kPositive),
    TANDEM_DF("task2_distance", "d_min_m", d_min_m, kPositive),
    TANDEM_DF("task2_distance", "d_max_m", d_max_m, kPositive),
    TANDEM_DF("task2_distance", "k_d1", k_d1, kPositive),
    TANDEM_DF("task2_distance", "k_d2", k_d2, kPositive),
    TANDEM_DF("task2_load_share", "k_gamma1_1", k_gamma1_1, kPositive),
    TANDEM_DF("task2_load_share", "k_gamma1_2", k_gamma1_2, kPositive),
    TANDEM_DF("task2_altitude", "k_z1", k_z1, kPositive),
    TANDEM_DF("task2_altitude", "k_z2", k_z2, kPositive),
    TANDEM_DF("task3_xy", "k_x1", k_x1, kPositive),
    TANDEM_DF("task3_xy", "k_x2", k_x2, kPositive),
    TANDEM_DF("task3_xy", "k_y1", k_y1, kPositive),
    TANDEM_DF("task3_xy", "k_y2", k_y2, kPositive),
    TANDEM_DF("task4_orientation", "k_gamma2_1", k_gamma2_1, kPositive),
    TANDEM_DF("task4_orientation", "k_gamma2_2", k_gamma2_2, kPositive),
    TANDEM_DF("task4_orientation", "k_psi1_1", k_psi1_1, kPositive),
    TANDEM_DF("task4_orientation", "k_psi1_2", k_psi1_2, kPositive),
    TANDEM_DF("task4_orientation", "k_psi2_1", k_psi2_1, kPositive),
    TANDEM_DF("task4_orientation", "k_psi2_2", k_psi2_2, kPositive),
    TANDEM_DF("numerics", "pinv_abs_tolerance", pinv.abs_tolerance, kNonNegative),
    TANDEM_DF("numerics", "pinv_rel_tolerance", pinv.rel_tolerance, kNonNegative),
    TANDEM_DF("numerics", "pinv_damping", pinv.damping, kNonNegative),
    TANDEM_DF("numerics", "h_min_m", h_min_m, kPositive),
    TANDEM_DF("numerics", "horizontal_min_m", horizontal_min_m, kPositive),
    TANDEM_DF("numerics", "coincident_m", coincident_m, kPositive),
    TANDEM_DF("numerics", "swing_min_m", swing_min_m, kPositive),
    TANDEM_DF("numerics", "d_small_m", d_small_m, kNonNegative),
    TANDEM_DF("numerics", "v_ref_min_m_s", v_ref_min_m_s, kPositive),
};

const IntField kIntFields[] = {
    TANDEM_IF("task1_obstacles", "n", potential_n, 2, 16, true),
    TANDEM_IF("task1_obstacles", "max_obstacles", max_obstacles, 0, 1 << 20, false),
    TANDEM_IF("task2_load_share", "force_window_samples", force_window_samples, 1, kMaxForceWindowSamples, false),
};

constexpr const char* kCombinationGroup = "combination";
constexpr const char* kCombinationKey = "mode";
constexpr const char* kFeedforwardKey = "swing_feedforward";

#undef TANDEM_DF
#undef TANDEM_IF

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& what) {
  throw ParamError("controller params (" + source + "): key '" + key + "': " + what);
}

std::string full_key(const char* group, const char* key) { return std::string(group) + "." + key; }

void check_double(const std::string& source, const std::string& key, double v, Rule rule) {
  std::ostringstream got;
  got.precision(17);
  got << v;
  if (!std::isfinite(v)) fail(source, key, "expected a finite number, got " + got.str());
  if (rule == Rule::kPositive && !(v > 0.0)) fail(source, key, "expected a number > 0, got " + got.str());
  if (rule == Rule::kNonNegative && !(v >= 0.0)) fail(source, key, "expected a number >= 0, got " + got.str());
}

void check_int(const std::string& source, const IntField& f, int v) {
  const std::string key = full_key(f.group, f.key);
  if (v < f.min || v > f.max)
    fail(source, key, "expected an integer in [" + std::to_string(f.min) + ", " + std::to_string(f.max) + "], got " +
                          std::to_string(v));
  if (f.even && (v % 2) != 0) fail(source, key, "expected an even integer, got " + std::to_string(v));
}

const nlohmann::json& group_of(const nlohmann::json& j, const std::string& source, const char* group,
                               const char* key) {
  if (!j.contains(group)) fail(source, full_key(group, key), "missing (group '" + std::string(group) + "' absent)");
  const auto& g = j.at(group);
  if (!g.is_object()) fail(source, group, "expected an object");
  if (!g.contains(key)) fail(source, full_key(group, key), "missing");
  return g.at(key);
}

}  // namespace

ControllerParams ControllerParams::from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw ParamError("controller params (" + source + "): expected a JSON object at the top level");
  // Unknown keys first: a misspelt key must not be reported as a missing one only.
  std::set<std::string> known_groups{kCombinationGroup};
  std::set<std::string> known_keys{full_key(kCombinationGroup, kCombinationKey),
                                   full_key(kCombinationGroup, kFeedforwardKey)};
  for (const auto& f : kDoubleFields) {
    known_groups.insert(f.group);
    known_keys.insert(full_key(f.group, f.key));
  }
  for (const auto& f : kIntFields) {
    known_groups.insert(f.group);
    known_keys.insert(full_key(f.group, f.key));
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!known_groups.count(it.key())) fail(source, it.key(), "unknown key");
    if (!it.value().is_object()) fail(source, it.key(), "expected an object");
    for (auto kt = it.value().begin(); kt != it.value().end(); ++kt) {
      const std::string k = it.key() + "." + kt.key();
      if (!known_keys.count(k)) fail(source, k, "unknown key");
    }
  }

  ControllerParams p;
  for (const auto& f : kDoubleFields) {
    const auto& v = group_of(j, source, f.group, f.key);
    const std::string key = full_key(f.group, f.key);
    if (!v.is_number()) fail(source, key, "expected a number, got " + v.dump());
    const double x = v.get<double>();
    check_double(source, key, x, f.rule);
    f.ref(p) = x;
  }
  for (const auto& f : kIntFields) {
    const auto& v = group_of(j, source, f.group, f.key);
    const std::string key = full_key(f.group, f.key);
    if (!v.is_number_integer()) fail(source, key, "expected an integer, got " + v.dump());
    const auto x = v.get<long long>();
    if (x < f.min || x > f.max)
      fail(source, key, "expected an integer in [" + std::to_string(f.min) + ", " + std::to_string(f.max) +
                            "], got " + std::to_string(x));
    f.ref(p) = static_cast<int>(x);
    check_int(source, f, f.ref(p));
  }
  {
    const auto& v = group_of(j, source, kCombinationGroup, kCombinationKey);
    const std::string key = full_key(kCombinationGroup, kCombinationKey);
    if (!v.is_string()) fail(source, key, "expected \"nested\" or \"strict_augmented\", got " + v.dump());
    const auto s = v.get<std::string>();
    if (s == "nested")
      p.combination = Combination::kNested;
    else if (s == "strict_augmented")
      p.combination = Combination::kStrictAugmented;
    else
      fail(source, key, "expected \"nested\" or \"strict_augmented\", got \"" + s + "\"");
  }
  {
    const auto& v = group_of(j, source, kCombinationGroup, kFeedforwardKey);
    if (!v.is_boolean())
      fail(source, full_key(kCombinationGroup, kFeedforwardKey), "expected true or false, got " + v.dump());
    p.swing_feedforward = v.get<bool>();
  }
  p.validate(source);
  return p;
}

ControllerParams ControllerParams::load_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ParamError("controller params (" + path + "): cannot open the file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::parse_error& e) {
    throw ParamError("controller params (" + path + "): not valid JSON: " + e.what());
  }
  return from_json(j, path);
}

nlohmann::json ControllerParams::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  ControllerParams copy = *this;
  for (const auto& f : kDoubleFields) j[f.group][f.key] = f.ref(copy);
  for (const auto& f : kIntFields) j[f.group][f.key] = f.ref(copy);
  j[kCombinationGroup][kCombinationKey] = combination_name(combination);
  j[kCombinationGroup][kFeedforwardKey] = swing_feedforward;
  return j;
}

void ControllerParams::validate(const std::string& source) const {
  ControllerParams copy = *this;
  for (const auto& f : kDoubleFields) check_double(source, full_key(f.group, f.key), f.ref(copy), f.rule);
  for (const auto& f : kIntFields) check_int(source, f, f.ref(copy));
  if (!(d_min_m < d_max_m))
    fail(source, "task2_distance.d_max_m", "must be greater than task2_distance.d_min_m");
  if (!(h_min_m < cable_length_m)) fail(source, "numerics.h_min_m", "must be below geometry.cable_length_m");
  const double d_cap = 2.0 * std::sqrt(cable_length_m * cable_length_m - h_min_m * h_min_m);
  if (!(d_max_m < d_cap))
    fail(source, "task2_distance.d_max_m",
         "must be below 2 sqrt(l^2 - h_min^2) = " + std::to_string(d_cap) + " m (the payload model's reach)");
}

}  // namespace tandem::controller
