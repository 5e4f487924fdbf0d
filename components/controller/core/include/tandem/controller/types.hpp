// Shared fixed-size types of the formation controller core, and angle wrapping.
//
// Configuration q = [x1, y1, z1, psi1, x2, y2, z2, psi2] (controller-notes.md): world frame W
// (NWU, z up), metres and radians. Vehicle 1 is the leading vehicle (erratum 4).
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace tandem::controller {

using Vector8 = Eigen::Matrix<double, 8, 1>;
using Row8 = Eigen::Matrix<double, 1, 8>;
using Matrix8 = Eigen::Matrix<double, 8, 8>;
using Vector3 = Eigen::Vector3d;
using Vector2 = Eigen::Vector2d;

/// Indices into q.
inline constexpr int kX1 = 0, kY1 = 1, kZ1 = 2, kPsi1 = 3, kX2 = 4, kY2 = 5, kZ2 = 6, kPsi2 = 7;

/// Position of vehicle i (1 or 2) inside q.
inline Vector3 vehicle_position(const Vector8& q, int i) { return q.segment<3>(i == 1 ? 0 : 4); }

/// Wraps an angle to (-pi, pi]. std::remainder is exact (IEEE 754), so the result is
/// deterministic and loses no bits for arguments of moderate size.
inline double wrap_angle(double a_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double r = std::remainder(a_rad, kTwoPi);
  if (r <= -std::numbers::pi) r += kTwoPi;
  return r;
}

}  // namespace tandem::controller
