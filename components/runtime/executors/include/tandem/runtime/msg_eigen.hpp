// Conversions between the message structs' fixed arrays and Eigen vectors, for shells.
#pragma once
#include <Eigen/Core>
#include <array>

#include "tandem/msg/messages.hpp"

namespace tandem::runtime {

inline Eigen::Vector3d to_eigen(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
inline Eigen::Vector3d to_eigen(const msg::Vec3& v) { return {v.x, v.y, v.z}; }
inline std::array<double, 3> to_array(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline msg::Vec3 to_vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace tandem::runtime
