// Shared helpers of the cable core tests: the Table 1 parameters from the repository's JSON
// file, and the paper's / spec's fixed geometry.
#pragma once
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <tandem/cable/cable_initial_states.hpp>
#include <tandem/cable/cable_model.hpp>
#include <tandem/cable/cable_params.hpp>

namespace tandem::cable::test {

constexpr int64_t kDtNs = 1'000'000;  // the project's 1 ms step

inline std::string source_dir() {
  const char* d = std::getenv("TANDEM_SOURCE_DIR");
  if (!d) throw std::runtime_error("TANDEM_SOURCE_DIR is not set (ctest sets it)");
  return d;
}

inline std::string table1_path() { return source_dir() + "/components/cable/core/params/table1.json"; }

/// Table 1 of the paper, read from components/cable/core/params/table1.json.
inline CableParams table1() { return load_cable_params_file(table1_path()); }

/// The same without air friction and drag (the spec's "without drag" runs).
inline CableParams table1_no_air() {
  CableParams p = table1();
  p.air_friction_n_s_m = 0.0;
  p.cable_drag_coefficient = 0.0;
  p.payload_drag_coefficient = 0.0;
  return p;
}

inline JointStates fixed_joints(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return {PointState{a, Eigen::Vector3d::Zero()}, PointState{b, Eigen::Vector3d::Zero()}};
}

}  // namespace tandem::cable::test
