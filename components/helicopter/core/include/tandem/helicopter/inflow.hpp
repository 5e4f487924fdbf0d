// Main-rotor uniform inflow, helicopter-model.md Section 3.2 (Eqs. 15.3-15.7): momentum theory
// with wake contraction eta_w, thrust coefficient clamped to +/-C_T,max, solved by Padfield's
// relaxed Newton iteration with a bisection fall-back.
//
// Consumes: advance ratio mu, normal-flow ratio mu_z (positive descending along z_B), blade
// pitch theta0 [rad], rotor constants, a warm start. Produces: lambda0 and C_T at the root.
#pragma once

namespace tandem::helicopter {

struct InflowConstants {
  double a_sigma = 0;       // a_mr * sigma
  double eta_w = 0.9;
  double C_T_max = 0.0055;  // clamp of C_T; <= 0 means "no clamp"
  double eps_lambda = 0.002;
  double relaxation = 0.6;
  double tolerance = 1e-9;
  int max_iterations = 50;
  int bisection_halvings = 60;
};

struct InflowSolution {
  double lambda0 = 0;
  double C_T = 0;
  int iterations = 0;
  bool used_bisection = false;
};

/// C_T(lambda0) of Eq. 15.4 with the clamp.
double thrust_coefficient(const InflowConstants& c, double mu, double mu_z, double theta0, double lambda0);
/// g0(lambda0) = lambda0 - C_T / (2 eta_w sqrt(Lambda)), whose root is the inflow.
double inflow_residual(const InflowConstants& c, double mu, double mu_z, double theta0, double lambda0);
/// The root, from `lambda_start`.
InflowSolution solve_inflow(const InflowConstants& c, double mu, double mu_z, double theta0, double lambda_start);

}  // namespace tandem::helicopter
