// The thrust authority of the X-Cell from its own parameters: how much thrust the main rotor
// can make, and so how far the thrust vector can tilt and how much horizontal acceleration it
// can give while the rotor still carries the vehicle and the load's pull.
//
// The thrust limit is the smaller of two limits of the model (helicopter-model.md 3.2, 4.1,
// 4.2): the thrust-coefficient clamp C_T,max, and the thrust at full collective d_col,max in
// hover inflow (mu = mu_z = 0, the rotor's worst case: forward speed lowers the inflow and
// raises the thrust at a given pitch). Both at the nominal rotor speed. A fraction of it is
// kept in reserve for the climb-rate loop, so the horizontal bound leaves collective to hold
// the height while the rotor is tilted.
//
// Consumes: Params, Environment (rho, g), the vertical pull of the load on the joint (N,
// downwards positive), the reserve. Produces: ThrustAuthority. Pure: no state.
#pragma once

#include "tandem/helicopter/model.hpp"

namespace tandem::helicopter {

struct ThrustAuthority {
  double thrust_ct_max_n = 0;        // C_T,max rho pi R^2 (Omega_nom R)^2
  double thrust_full_collective_n = 0;  // thrust at d_col,max in hover inflow
  double thrust_max_n = 0;           // the smaller of the two
  double thrust_usable_n = 0;        // (1 - reserve) thrust_max_n
  double vertical_n = 0;             // m g + load pull: what the rotor must carry vertically
  bool can_hover = false;            // thrust_usable_n > vertical_n
  double tilt_max_rad = 0;           // acos(vertical / usable), 0 when it cannot hover
  double a_horizontal_max_m_s2 = 0;  // sqrt(usable^2 - vertical^2) / m, 0 when it cannot hover
};

/// load_down_n: the load's downward pull on the joint (positive down, e.g. -F_z in W);
/// thrust_reserve in [0, 1). Throws std::invalid_argument for a reserve outside it.
ThrustAuthority thrust_authority(const Params& prm, const Environment& env, double load_down_n,
                                 double thrust_reserve);

/// The tilt and horizontal-acceleration part of thrust_authority() for a usable thrust already
/// known (the adaptation stage computes it once and re-evaluates this per sample as the load's
/// pull changes): vertical_n is what the rotor must carry vertically, mass_kg the vehicle's.
/// Fills vertical_n, can_hover, tilt_max_rad and a_horizontal_max_m_s2 of `base`.
ThrustAuthority authority_for_vertical(ThrustAuthority base, double mass_kg, double vertical_n);

}  // namespace tandem::helicopter
