// ControllerParams <-> JSON, with strict key checking; see controller_params.hpp.
#include "tandem/controller/controller_params.hpp"

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tandem/common/json_reader.hpp"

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
    TANDEM_DF("task3_xy", "k_swing_1_s", k_swing_1_s, kNonNegative),
    TANDEM_DF("task4_orientation", "k_gamma2_1", k_gamma2_1, kPositive),
    TANDEM_DF("task4_orientation", "k_gamma2_2", k_gamma2_2, kPositive),
    TANDEM_DF("task4_orientation", "k_psi1_1", k_psi1_1, kPositive),
    TANDEM_DF("task4_orientation", "k_psi1_2", k_psi1_2, kPositive),
    TANDEM_DF("task4_orientation", "k_psi2_1", k_psi2_1, kPositive),
    TANDEM_DF("task4_orientation", "k_psi2_2", k_psi2_2, kPositive),
    TANDEM_DF("task4_wind", "deflection_on_rad", wind_deflection_on_rad, kNonNegative),
    TANDEM_DF("task4_wind", "deflection_off_rad", wind_deflection_off_rad, kNonNegative),
    TANDEM_DF("task4_wind", "force_on_n", wind_force_on_n, kNonNegative),
    TANDEM_DF("task4_wind", "force_off_n", wind_force_off_n, kNonNegative),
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
    TANDEM_IF("task3_xy", "swing_mean_samples", swing_mean_samples, 1, 1 << 20, false),
    TANDEM_IF("task4_wind", "mean_samples", wind_mean_samples, 1, 1 << 20, false),
};

constexpr const char* kCombinationGroup = "combination";
constexpr const char* kCombinationKey = "mode";
constexpr const char* kFeedforwardKey = "swing_feedforward";

#undef TANDEM_DF
#undef TANDEM_IF

using config::JsonReader;

/// Reads the object group by group; every group reader is made once, so its keys are checked once.
class GroupedReader {
 public:
  explicit GroupedReader(JsonReader& root) : root_(root) {
    // Unknown keys first: a misspelt key must not be reported as a missing one only.
    std::map<std::string, std::vector<std::string>> layout;
    for (const auto& f : kDoubleFields) layout[f.group].push_back(f.key);
    for (const auto& f : kIntFields) layout[f.group].push_back(f.key);
    layout[kCombinationGroup] = {kCombinationKey, kFeedforwardKey};
    std::vector<std::string> groups;
    for (const auto& [g, keys] : layout) groups.push_back(g);
    root_.known_keys(groups);
    for (const auto& [g, keys] : layout)
      if (root_.has(g)) group(g).known_keys(keys);
  }
  JsonReader& group(const std::string& name) {
    auto it = groups_.find(name);
    if (it == groups_.end()) it = groups_.emplace(name, root_.child(name)).first;
    return it->second;
  }

 private:
  JsonReader& root_;
  std::map<std::string, JsonReader> groups_;
};

ControllerParams read_params(JsonReader& root) {
  GroupedReader r(root);
  ControllerParams p;
  for (const auto& f : kDoubleFields) {
    JsonReader& g = r.group(f.group);
    f.ref(p) = f.rule == Rule::kPositive ? g.number_above(f.key, 0.0) : g.number_at_least(f.key, 0.0);
  }
  for (const auto& f : kIntFields) {
    JsonReader& g = r.group(f.group);
    const int64_t v = g.integer_in(f.key, f.min, f.max);
    if (f.even && (v % 2) != 0) g.fail_key(f.key, "expected an even integer, got " + std::to_string(v));
    f.ref(p) = static_cast<int>(v);
  }
  {
    JsonReader& g = r.group(kCombinationGroup);
    p.combination = g.one_of(kCombinationKey, {"nested", "strict_augmented"}) == "nested" ? Combination::kNested
                                                                                          : Combination::kStrictAugmented;
    p.swing_feedforward = g.boolean(kFeedforwardKey);
  }
  // Consistency of the values read.
  if (p.wind_deflection_on_rad > 0.0) {
    JsonReader& wind = r.group("task4_wind");
    if (!(p.wind_deflection_on_rad < 1.5))
      wind.fail_key("deflection_on_rad", "must be below 1.5 rad (a cable angle; 0 = off)");
    if (!(p.wind_deflection_off_rad < p.wind_deflection_on_rad))
      wind.fail_key("deflection_off_rad", "must be below task4_wind.deflection_on_rad");
  }
  if (p.wind_force_on_n > 0.0 && !(p.wind_force_off_n < p.wind_force_on_n))
    r.group("task4_wind").fail_key("force_off_n", "must be below task4_wind.force_on_n");
  JsonReader& distance = r.group("task2_distance");
  if (!(p.d_min_m < p.d_max_m)) distance.fail_key("d_max_m", "must be greater than task2_distance.d_min_m");
  if (!(p.h_min_m < p.cable_length_m)) r.group("numerics").fail_key("h_min_m", "must be below geometry.cable_length_m");
  const double d_cap = 2.0 * std::sqrt(p.cable_length_m * p.cable_length_m - p.h_min_m * p.h_min_m);
  if (!(p.d_max_m < d_cap))
    distance.fail_key("d_max_m", "must be below 2 sqrt(l^2 - h_min^2) = " + std::to_string(d_cap) +
                                     " m (the payload model's reach)");
  return p;
}

}  // namespace

ControllerParams ControllerParams::from_json(const nlohmann::json& j, const std::string& source) {
  return config::rethrow_as<ParamError>([&] {
    JsonReader root(j, source);
    return read_params(root);
  });
}

ControllerParams ControllerParams::load_file(const std::string& path) {
  return from_json(config::rethrow_as<ParamError>([&] { return config::read_json_file(path); }), path);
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

// The struct is checked by the loader itself (to_json() round-trips exactly), so the ranges and
// the consistency rules live in one place.
void ControllerParams::validate(const std::string& source) const { from_json(to_json(), source); }

}  // namespace tandem::controller
