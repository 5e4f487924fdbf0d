// Frames of helicopter-model.md Section 2.
//
// Inside the model: N = NED (x north, y east, z down), B = FRD body. The project's world frame
// W is NWU (x north, y west, z up, the brief's frame) and the client body frame B' is FLU.
// The conversion is the constant proper rotation T = diag(1, -1, -1) (Section 2.3); it maps
// N <-> W and FRD <-> FLU alike, and T = T^-1 = T^T.
#pragma once
#include <Eigen/Core>
#include <cmath>

namespace tandem::helicopter {

/// The named world-frame choice of Section 2.3: W = NWU. Never mixed with ENU in this core.
inline const Eigen::Matrix3d& T_world_from_ned() {
  static const Eigen::Matrix3d T = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return T;
}

/// Apply T (NED <-> NWU, FRD <-> FLU) without a matrix product.
inline Eigen::Vector3d flip_yz(const Eigen::Vector3d& v) { return Eigen::Vector3d(v.x(), -v.y(), -v.z()); }

/// R_NB of a unit quaternion [q0, q1, q2, q3] (Hamilton, scalar first, body -> NED), Section 2.2.
inline Eigen::Matrix3d rotation_from_quat(const Eigen::Vector4d& q) {
  const double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  Eigen::Matrix3d R;
  R << 1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2),
      2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1),
      2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2);
  return R;
}

/// Aerospace 3-2-1 Euler angles [phi, theta, psi] of R = Rz(psi) Ry(theta) Rx(phi), Section 2.2.
inline Eigen::Vector3d euler_from_quat(const Eigen::Vector4d& q) {
  const double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  const double s = std::fmax(-1.0, std::fmin(1.0, 2 * (q0 * q2 - q3 * q1)));
  return Eigen::Vector3d(std::atan2(2 * (q0 * q1 + q2 * q3), 1 - 2 * (q1 * q1 + q2 * q2)), std::asin(s),
                         std::atan2(2 * (q0 * q3 + q1 * q2), 1 - 2 * (q2 * q2 + q3 * q3)));
}

/// Quaternion of 3-2-1 Euler angles, Section 2.2.
inline Eigen::Vector4d quat_from_euler(double phi, double theta, double psi) {
  const double cf = std::cos(phi / 2), sf = std::sin(phi / 2);
  const double ct = std::cos(theta / 2), st = std::sin(theta / 2);
  const double cp = std::cos(psi / 2), sp = std::sin(psi / 2);
  return Eigen::Vector4d(cf * ct * cp + sf * st * sp, sf * ct * cp - cf * st * sp, cf * st * cp + sf * ct * sp,
                         cf * ct * sp - sf * st * cp);
}

/// Section 2.3: quat_W = [q0, q1, -q2, -q3] (body FLU -> world NWU); the map is its own inverse.
inline Eigen::Vector4d quat_world_from_ned(const Eigen::Vector4d& q) { return Eigen::Vector4d(q[0], q[1], -q[2], -q[3]); }

}  // namespace tandem::helicopter
