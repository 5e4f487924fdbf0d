// helicopter-model.md Section 3.2.
#include "tandem/helicopter/inflow.hpp"

#include <cmath>

namespace tandem::helicopter {

double thrust_coefficient(const InflowConstants& c, double mu, double mu_z, double theta0, double lambda0) {
  // Eq. 15.4: C_T = (a sigma / 2) [theta0 (1/3 + mu^2/2) + (mu_z - lambda0)/2], clamped.
  double ct = 0.5 * c.a_sigma * (theta0 * (1.0 / 3.0 + 0.5 * mu * mu) + 0.5 * (mu_z - lambda0));
  if (c.C_T_max > 0) ct = std::fmax(-c.C_T_max, std::fmin(c.C_T_max, ct));
  return ct;
}

namespace {
double big_lambda(const InflowConstants& c, double mu, double mu_z, double lambda0) {
  const double d = lambda0 - mu_z;
  return std::fmax(mu * mu + d * d, c.eps_lambda * c.eps_lambda);
}
}  // namespace

double inflow_residual(const InflowConstants& c, double mu, double mu_z, double theta0, double lambda0) {
  const double ct = thrust_coefficient(c, mu, mu_z, theta0, lambda0);
  return lambda0 - ct / (2.0 * c.eta_w * std::sqrt(big_lambda(c, mu, mu_z, lambda0)));
}

InflowSolution solve_inflow(const InflowConstants& c, double mu, double mu_z, double theta0, double lambda_start) {
  InflowSolution out;
  double lam = lambda_start;
  bool ok = false;
  for (int j = 0; j < c.max_iterations; ++j) {
    const double ct = thrust_coefficient(c, mu, mu_z, theta0, lam);
    const double L = big_lambda(c, mu, mu_z, lam);
    const double sL = std::sqrt(L);
    // Padfield's relaxed Newton step as adapted in [G15].
    const double den = 2.0 * c.eta_w * L * sL + 0.25 * c.a_sigma * L - ct * (mu_z - lam);
    if (!(std::isfinite(den)) || den == 0.0) break;
    const double h = -(2.0 * c.eta_w * lam * sL - ct) * L / den;
    if (!std::isfinite(h)) break;
    const double next = lam + c.relaxation * h;
    out.iterations = j + 1;
    const bool done = std::fabs(next - lam) < c.tolerance;
    lam = next;
    if (done) {
      ok = true;
      break;
    }
  }
  if (!ok || !std::isfinite(lam)) {
    // Bisection of g0 on [-1, 1]: g0(-1) < 0 < g0(1) because |C_T| <= C_T,max.
    double lo = -1.0, hi = 1.0;
    for (int i = 0; i < c.bisection_halvings; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (inflow_residual(c, mu, mu_z, theta0, mid) > 0.0) hi = mid; else lo = mid;
    }
    lam = 0.5 * (lo + hi);
    out.used_bisection = true;
  }
  out.lambda0 = lam;
  out.C_T = thrust_coefficient(c, mu, mu_z, theta0, lam);
  return out;
}

}  // namespace tandem::helicopter
