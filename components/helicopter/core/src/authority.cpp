// Thrust authority of the X-Cell (authority.hpp).
#include "tandem/helicopter/authority.hpp"

#include <cmath>
#include <stdexcept>

namespace tandem::helicopter {

ThrustAuthority thrust_authority(const Params& P, const Environment& env, double load_down_n, double reserve) {
  if (!(reserve >= 0.0 && reserve < 1.0)) throw std::invalid_argument("thrust_authority: reserve must be in [0, 1)");
  constexpr double kPi = 3.14159265358979323846;
  const double V_tip = P.Omega_nom_rad_s * P.R_mr_m;
  const double q_area = env.rho_kg_m3 * kPi * P.R_mr_m * P.R_mr_m * V_tip * V_tip;  // thrust at C_T = 1
  ThrustAuthority a;
  a.thrust_ct_max_n = P.C_T_max * q_area;
  const InflowSolution full = solve_inflow(inflow_constants(P), 0.0, 0.0, P.d_col_max_rad, P.lambda0_first_call);
  a.thrust_full_collective_n = full.C_T * q_area;
  a.thrust_max_n = std::fmin(a.thrust_ct_max_n, a.thrust_full_collective_n);
  a.thrust_usable_n = (1.0 - reserve) * a.thrust_max_n;
  return authority_for_vertical(a, P.m_kg, P.m_kg * env.g_m_s2 + load_down_n);
}

ThrustAuthority authority_for_vertical(ThrustAuthority a, double mass_kg, double vertical_n) {
  a.vertical_n = vertical_n;
  a.can_hover = a.thrust_usable_n > vertical_n && vertical_n > 0.0;
  a.tilt_max_rad = 0.0;
  a.a_horizontal_max_m_s2 = 0.0;
  if (a.can_hover) {
    a.tilt_max_rad = std::acos(vertical_n / a.thrust_usable_n);
    a.a_horizontal_max_m_s2 = std::sqrt(a.thrust_usable_n * a.thrust_usable_n - vertical_n * vertical_n) / mass_kg;
  }
  return a;
}

}  // namespace tandem::helicopter
