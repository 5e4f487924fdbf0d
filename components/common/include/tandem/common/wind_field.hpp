// The wind field every aerodynamic term reads: uniform wind vectors active in time windows,
// scaled down inside axis-aligned shelter boxes (the air behind a building). Plain data, the
// same numbers whether it came from the scenario or from the wind topic.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace tandem::physics {

struct WindWindow {
  int64_t t_start_ns = 0;  // active for t in [t_start_ns, t_end_ns)
  int64_t t_end_ns = 0;
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();
};

struct ShelterBox {
  Eigen::Vector3d min_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_world_m = Eigen::Vector3d::Zero();
  double factor = 0.0;  // wind multiplier inside the box: 0 = calm, 1 = no shelter
};

struct WindField {
  std::vector<WindWindow> windows;
  std::vector<ShelterBox> shelters;

  /// Wind velocity at point p and time t. Active windows add up (in list order, so the sum
  /// is the same on every run); inside overlapping shelters the smallest factor applies.
  Eigen::Vector3d at(const Eigen::Vector3d& p_world_m, int64_t t_ns) const {
    return shelter_factor(p_world_m) * uniform_at(t_ns);
  }

  /// The sum of the windows active at t, before any shelter: the same for every point, so a
  /// model evaluating many points at one instant computes it once (at() is exactly
  /// shelter_factor(p) * uniform_at(t), bit for bit).
  Eigen::Vector3d uniform_at(int64_t t_ns) const {
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (const WindWindow& win : windows) {
      if (t_ns >= win.t_start_ns && t_ns < win.t_end_ns) w += win.v_world_m_s;
    }
    return w;
  }

  /// The wind multiplier at p: the smallest factor of the shelters containing it, else 1.
  double shelter_factor(const Eigen::Vector3d& p_world_m) const {
    double factor = 1.0;
    for (const ShelterBox& box : shelters) {
      const bool inside = (p_world_m.array() >= box.min_world_m.array()).all() &&
                          (p_world_m.array() <= box.max_world_m.array()).all();
      if (inside && box.factor < factor) factor = box.factor;
    }
    return factor;
  }
};

}  // namespace tandem::physics
