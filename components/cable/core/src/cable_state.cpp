#include "tandem/cable/cable_state.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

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

namespace {
constexpr uint64_t kFnvOffset = 1469598103934665603ull;
constexpr uint64_t kFnvPrime = 1099511628211ull;

uint64_t fnv1a(uint64_t h, const void* data, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= kFnvPrime;
  }
  return h;
}
}  // namespace

uint64_t digest(const CableState& s) {
  const int64_t n = s.masses_per_cable;
  uint64_t h = fnv1a(kFnvOffset, &n, sizeof n);
  const std::span<const double> v = s.flat_view();
  return fnv1a(h, v.data(), v.size_bytes());
}

}  // namespace tandem::cable
