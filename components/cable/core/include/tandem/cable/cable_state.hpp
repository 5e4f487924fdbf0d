// The state of the two cables and the payload: positions and velocities of 2 N + 1 point
// masses in the world frame W (x north, y west, z up), N = masses_per_cable (39 -> 79 masses,
// 474 numbers).
//
// Mass order (fixed; it is also the order of the flat vector and of every reduction):
//   index c*N + (j-1)  node j (1..N, counted from the joint) of cable c (0 or 1)
//   index 2N           the payload
// Flat layout: [p_0, p_1, ..., p_{2N}, v_0, ..., v_{2N}], 3 doubles each, [m] then [m/s].
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <tandem/common/hook_spring.hpp>

namespace tandem::cable {

constexpr int kCableCount = 2;

struct CableState {
  int masses_per_cable = 0;
  Eigen::VectorXd flat;  // see the layout above

  /// All masses at the origin, at rest.
  static CableState zeros(int masses_per_cable);

  int mass_count() const { return 2 * masses_per_cable + 1; }
  int payload_index() const { return 2 * masses_per_cable; }
  /// Index of node j (1-based from the joint, 1..N) of cable c (0 or 1).
  int node_index(int cable, int node) const { return cable * masses_per_cable + (node - 1); }

  auto p_world_m(int i) { return flat.segment<3>(3 * i); }
  auto v_world_m_s(int i) { return flat.segment<3>(3 * (mass_count() + i)); }
  Eigen::Vector3d p_world_m(int i) const { return flat.segment<3>(3 * i); }
  Eigen::Vector3d v_world_m_s(int i) const { return flat.segment<3>(3 * (mass_count() + i)); }
  tandem::physics::PointState point(int i) const { return {p_world_m(i), v_world_m_s(i)}; }
  void set_point(int i, const tandem::physics::PointState& s) {
    p_world_m(i) = s.p_world_m;
    v_world_m_s(i) = s.v_world_m_s;
  }

  /// The whole state as one contiguous array of doubles (the digest's input).
  std::span<const double> flat_view() const { return {flat.data(), static_cast<std::size_t>(flat.size())}; }
};

/// 64-bit XXH3 over the bytes of flat_view() (and the mass count), so two states digest
/// equal only if every double has the same bits (-0.0 and NaN payloads included).
uint64_t digest(const CableState& s);

}  // namespace tandem::cable
