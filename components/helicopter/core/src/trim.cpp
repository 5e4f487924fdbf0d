// Trim (helicopter-model.md Section 7.1).
#include "tandem/helicopter/trim.hpp"

#include <Eigen/LU>
#include <cmath>

#include "tandem/helicopter/frames.hpp"

namespace tandem::helicopter {

using Vec9 = Eigen::Matrix<double, 9, 1>;

namespace {
// Unknowns: [d_col, d_lat, d_lon, d_r_cmd, d_t, phi, theta, a1, b1].
State build_state(const Params& P, const TrimRequest& req, const Vec9& z, double lambda_warm, ServoInputs& in) {
  State s;
  s.x.setZero();
  const double Omega = req.Omega_rad_s > 0 ? req.Omega_rad_s : P.Omega_nom_rad_s;
  in.d_col_rad = z[0];
  in.d_lat_rad = z[1];
  in.d_lon_rad = z[2];
  in.d_r_cmd_rad = z[3];
  in.d_t = z[4];
  const Eigen::Vector4d q = quat_from_euler(z[5], z[6], -req.psi_world_rad);
  s.x.segment<3>(kPn) = flip_yz(req.p_world_m);
  s.x.segment<4>(kQuat) = q;
  s.x.segment<3>(kVb) = rotation_from_quat(q).transpose() * flip_yz(req.v_ground_world_m_s);
  s.x[kA1] = z[7];
  s.x[kB1] = z[8];
  s.x[kOmega] = Omega;
  set_servos_at_rest(P, in, s.x);
  s.lambda0_warm = lambda_warm;
  return s;
}

Vec9 residual_of(const Params& P, const Environment& env, const TrimRequest& req, const Vec9& z, double& lambda_warm,
                 State* state_out, ModelDiagnostics* diag_out) {
  ServoInputs in;
  Params Pg = P;
  Pg.ground.enabled = false;  // trims are free-flight equilibria
  // Evaluate twice: the second evaluation is warm-started at the first one's root, so the
  // residual does not carry the inflow solver's stopping error (Section 3.2).
  ModelDiagnostics dg;
  State s = build_state(P, req, z, lambda_warm, in);
  state_derivative(Pg, s.x, lambda_warm, in, env, HookInput{}, 0.0, req.load_force_world_n, &dg);
  lambda_warm = dg.lambda0;
  s.lambda0_warm = lambda_warm;
  const StateVector xd = state_derivative(Pg, s.x, lambda_warm, in, env, HookInput{}, 0.0, req.load_force_world_n, &dg);
  Vec9 r;
  r << xd[kVb], xd[kVb + 1], xd[kVb + 2], xd[kWb], xd[kWb + 1], xd[kWb + 2], xd[kA1], xd[kB1], xd[kOmega];
  if (state_out) *state_out = s;
  if (diag_out) *diag_out = dg;
  return r;
}
}  // namespace

Vec9 trim_residual(const Params& P, const Environment& env, const TrimRequest& req, const Vec9& z, State* state_out,
                   ModelDiagnostics* diag) {
  double lam = P.lambda0_first_call;
  // A few warm-up solves so the warm start is at this point's root.
  for (int i = 0; i < 2; ++i) residual_of(P, env, req, z, lam, nullptr, nullptr);
  return residual_of(P, env, req, z, lam, state_out, diag);
}

TrimResult solve_trim(const Params& P, const Environment& env, const TrimRequest& req) {
  TrimResult out;
  Vec9 z;
  z << 0.10, 0.0, 0.0, 0.07, 0.55, 0.08, 0.0, 0.0, 0.0;
  double lam = P.lambda0_first_call;
  Vec9 r = residual_of(P, env, req, z, lam, nullptr, nullptr);
  int it = 0;
  for (; it < 60 && r.cwiseAbs().maxCoeff() >= 1e-11; ++it) {
    Eigen::Matrix<double, 9, 9> J;
    for (int k = 0; k < 9; ++k) {
      const double hk = 1e-7;
      Vec9 zp = z, zm = z;
      zp[k] += hk;
      zm[k] -= hk;
      double lp = lam, lm = lam;
      J.col(k) = (residual_of(P, env, req, zp, lp, nullptr, nullptr) - residual_of(P, env, req, zm, lm, nullptr, nullptr)) /
                 (2.0 * hk);
    }
    const Vec9 dz = J.fullPivLu().solve(-r);
    // Damped Newton: halve the step until the residual decreases.
    double a = 1.0;
    Vec9 z_new = z + dz;
    double l_new = lam;
    Vec9 r_new = residual_of(P, env, req, z_new, l_new, nullptr, nullptr);
    for (int ls = 0; ls < 20 && !(r_new.norm() < r.norm()); ++ls) {
      a *= 0.5;
      z_new = z + a * dz;
      l_new = lam;
      r_new = residual_of(P, env, req, z_new, l_new, nullptr, nullptr);
    }
    z = z_new;
    lam = l_new;
    r = r_new;
  }
  r = residual_of(P, env, req, z, lam, &out.state, &out.diag);
  out.iterations = it;
  out.max_residual = r.cwiseAbs().maxCoeff();
  out.converged = out.max_residual < 1e-10;
  out.inputs.d_col_rad = z[0];
  out.inputs.d_lat_rad = z[1];
  out.inputs.d_lon_rad = z[2];
  out.inputs.d_r_cmd_rad = z[3];
  out.inputs.d_t = z[4];
  out.phi_rad = z[5];
  out.theta_rad = z[6];
  out.a1_rad = z[7];
  out.b1_rad = z[8];
  out.d_r_actual_rad = z[3] + P.d_r_trim_rad;
  return out;
}

InitialCondition initial_state_hover_trim(const Params& P, const Environment& env, const Eigen::Vector3d& p_world_m,
                                          double psi_world_rad) {
  TrimRequest req;
  req.p_world_m = p_world_m;
  req.psi_world_rad = psi_world_rad;
  const TrimResult t = solve_trim(P, env, req);
  if (!t.converged) throw std::runtime_error("initial_state_hover_trim: trim did not converge (residual " +
                                             std::to_string(t.max_residual) + ")");
  return InitialCondition{t.state, t.inputs};
}

}  // namespace tandem::helicopter
