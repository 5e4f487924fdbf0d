#include "tandem/cable/cable_state.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

#include "tandem/common/hash64.hpp"

namespace tandem::cable {

CableState CableState::zeros(int masses_per_cable) {
  if (masses_per_cable < 1) {
    throw std::invalid_argument("CableState::zeros: masses_per_cable must be >= 1, got " +
                                std::to_string(masses_per_cable));
  }
  CableState s;
  s.masses_per_cable = masses_per_cable;
  s.flat = Eigen::VectorXd::Zero(6 * s.mass_count());
  return s;
}


uint64_t digest(const CableState& s) {
  const int64_t n = s.masses_per_cable;
  const uint64_t h = common::hash64(&n, sizeof n);
  const std::span<const double> v = s.flat_view();
  return common::hash64(v.data(), v.size_bytes(), h);
}

}  // namespace tandem::cable
