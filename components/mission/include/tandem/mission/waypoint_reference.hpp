// Rest-to-rest reference through timed waypoints: on each segment [t_i, t_{i+1}] the payload
// reference moves along the straight line with the quintic (minimum-jerk) profile
// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, so position, velocity and acceleration are continuous
// and velocity and acceleration vanish at every waypoint. Before the first waypoint and after
// the last the reference rests. Pure: no clock, no middleware.
#pragma once
#include <Eigen/Core>
#include <stdexcept>
#include <utility>
#include <vector>

namespace tandem::mission {

struct ReferencePoint {
  Eigen::Vector3d p_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d j_m_s3 = Eigen::Vector3d::Zero();
};

class WaypointReference {
 public:
  /// (t_s, p_m) with strictly increasing times; at least two.
  explicit WaypointReference(std::vector<std::pair<double, Eigen::Vector3d>> waypoints) : wp_(std::move(waypoints)) {
    if (wp_.size() < 2) throw std::invalid_argument("WaypointReference: needs at least two waypoints");
    for (std::size_t i = 1; i < wp_.size(); ++i)
      if (!(wp_[i].first > wp_[i - 1].first)) throw std::invalid_argument("WaypointReference: times must increase");
  }

  ReferencePoint sample(double t_s) const {
    ReferencePoint r;
    if (t_s <= wp_.front().first) {
      r.p_m = wp_.front().second;
      return r;
    }
    if (t_s >= wp_.back().first) {
      r.p_m = wp_.back().second;
      return r;
    }
    std::size_t i = 1;
    while (wp_[i].first < t_s) ++i;
    const double t0 = wp_[i - 1].first, T = wp_[i].first - t0;
    const Eigen::Vector3d d = wp_[i].second - wp_[i - 1].second;
    const double u = (t_s - t0) / T;
    const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
    const double s = 10 * u3 - 15 * u4 + 6 * u5;
    const double ds = (30 * u2 - 60 * u3 + 30 * u4) / T;
    const double dds = (60 * u - 180 * u2 + 120 * u3) / (T * T);
    const double ddds = (60 - 360 * u + 360 * u2) / (T * T * T);
    r.p_m = wp_[i - 1].second + s * d;
    r.v_m_s = ds * d;
    r.a_m_s2 = dds * d;
    r.j_m_s3 = ddds * d;
    return r;
  }

 private:
  std::vector<std::pair<double, Eigen::Vector3d>> wp_;
};

}  // namespace tandem::mission
