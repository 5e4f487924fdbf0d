// Trim solver of helicopter-model.md Section 7.1: 9 unknowns (d_col, d_lat, d_lon, d_r_cmd,
// d_t, phi, theta, a1, b1), 9 equations (u,v,w,p,q,r,a1,b1,Omega derivatives = 0) at a
// given ground velocity, wind, heading and static joint force; p = q = r = 0, servos at rest.
// Newton with a central finite-difference Jacobian, started at [0.10, 0, 0, 0.07, 0.55, 0.08,
// 0, 0, 0]. Ground contact is not in the equations (the trim point is 100 m up by default).
//
// Consumes: Params, Environment (rho, g, wind_world), TrimRequest. Produces: TrimResult with a
// State and ServoInputs in which the model is in equilibrium (residual < 1e-10 when converged).
#pragma once
#include <Eigen/Core>

#include "tandem/helicopter/model.hpp"

namespace tandem::helicopter {

struct TrimRequest {
  Eigen::Vector3d v_ground_world_m_s = Eigen::Vector3d::Zero();  // level flight: z component 0
  Eigen::Vector3d load_force_world_n = Eigen::Vector3d::Zero();  // static force at the joint
  double psi_world_rad = 0;
  Eigen::Vector3d p_world_m = Eigen::Vector3d(0, 0, 100);
  double Omega_rad_s = -1.0;  // < 0: Omega_nom
};

struct TrimResult {
  bool converged = false;
  int iterations = 0;
  double max_residual = 0;  // largest |derivative| of the 9 equations
  ServoInputs inputs;       // commands (d_r_cmd: without the d_r_trim offset)
  State state;              // servos at rest, lambda0_warm = converged inflow
  double phi_rad = 0, theta_rad = 0;  // FRD / NED 3-2-1 (the spec's table convention)
  double a1_rad = 0, b1_rad = 0;
  double d_r_actual_rad = 0;          // d_r_cmd + d_r_trim
  ModelDiagnostics diag;              // at the trim point
};

TrimResult solve_trim(const Params& prm, const Environment& env, const TrimRequest& req = {});

/// The hover trim as an initial condition at p_world, heading psi_world (world frame).
InitialCondition initial_state_hover_trim(const Params& prm, const Environment& env, const Eigen::Vector3d& p_world_m,
                                          double psi_world_rad = 0.0);

/// The 9 trim residuals at given unknowns (exposed for tests).
Eigen::Matrix<double, 9, 1> trim_residual(const Params& prm, const Environment& env, const TrimRequest& req,
                                          const Eigen::Matrix<double, 9, 1>& unknowns, State* state_out = nullptr,
                                          ModelDiagnostics* diag = nullptr);

}  // namespace tandem::helicopter
