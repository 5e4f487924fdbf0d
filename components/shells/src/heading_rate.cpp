// Helpers shared by the shells that read tandem/vehicle_state.
#include <algorithm>
#include <cmath>

#include "tandem/shells/shells.hpp"

namespace tandem::shells {

double heading_rate_world_rad_s(const msg::VehicleState& v) {
  const double w = v.q_world_body[0], x = v.q_world_body[1], y = v.q_world_body[2], z = v.q_world_body[3];
  const double phi = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const double theta = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
  const double c = std::max(std::cos(theta), 1e-6);
  return (v.omega_body_rad_s[1] * std::sin(phi) + v.omega_body_rad_s[2] * std::cos(phi)) / c;
}

}  // namespace tandem::shells
