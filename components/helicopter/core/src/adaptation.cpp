// Adaptation stage, helicopter-model.md Section 8.
#include "tandem/helicopter/adaptation.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>

#include "number_sections.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/helicopter/frames.hpp"

namespace tandem::helicopter {

namespace {
constexpr double kPi = 3.14159265358979323846;
inline double clampd(double x, double lo, double hi) { return std::fmax(lo, std::fmin(hi, x)); }

/// Conditional integration (Section 8.5): freeze when the loop output was clamped and the error
/// would deepen the clamp. `sat` = +1 clamped high, -1 clamped low, 0 free; `sense` = +1 when a
/// positive error raises the clamped output.
inline void integrate(double& I, double err, double dt, int sat, double sense, double gain, double contrib_max) {
  const double push = sense * err;
  if ((sat > 0 && push > 0) || (sat < 0 && push < 0)) return;
  I += err * dt;
  if (gain > 0) I = clampd(I, -contrib_max / gain, contrib_max / gain);
}
inline int sat_of(double unclamped, double lo, double hi) { return unclamped > hi ? 1 : (unclamped < lo ? -1 : 0); }
}  // namespace

std::string default_adaptation_gains_path() { return std::string(TANDEM_HELICOPTER_PARAMS_DIR) + "/adaptation_gains.json"; }

AdaptationGains load_adaptation_gains(const std::string& path) { return adaptation_gains_from_json(read_json_file(path), path); }

namespace {
AdaptationGains read_adaptation_gains(config::JsonReader& root) {
  AdaptationGains k;
  root.one_of("schema", {"tandem.helicopter.adaptation.v1"});
  k.controller_period_s = root.number_in("controller_period_s", 1e-4, 0.1);
  {
    config::JsonReader s = root.child("velocity");
    k.Kv_1_s = s.number_in("Kv_1_s", 0, 20);
    k.Kvi_1_s2 = s.number_in("Kvi_1_s2", 0, 20);
    k.a_max_m_s2 = s.number_in("a_max_m_s2", 0.1, 20);
    k.att_max_rad = s.number_in("att_max_deg", 1, 60) * kPi / 180.0;
    k.authority_bound = s.boolean("authority_bound");
    k.thrust_reserve = s.number_in("thrust_reserve", 0, 0.9);
    s.done();
  }
  detail::read_numbers(root, "vertical",
                       {{"Kz_1_s", &k.Kz_1_s, 0, 50},
                        {"Kzi_1_s2", &k.Kzi_1_s2, 0, 50},
                        {"Z_col_m_s2_rad", &k.Z_col_m_s2_rad, 1, 1e4},
                        {"cos_floor", &k.cos_floor, 0.1, 1}});
  detail::read_numbers(root, "attitude",
                       {{"Kphi_1_s", &k.Kphi_1_s, 0, 200},
                        {"Ktheta_1_s", &k.Ktheta_1_s, 0, 200},
                        {"rate_max_rad_s", &k.rate_max_rad_s, 0.01, 20},
                        {"r_max_rad_s", &k.r_max_rad_s, 0.01, 20}});
  detail::read_numbers(root, "rate",
                       {{"Kpp_rad_per_rad_s", &k.Kpp, 0, 1},
                        {"Kip_rad_per_rad", &k.Kip, 0, 10},
                        {"Kpq_rad_per_rad_s", &k.Kpq, 0, 1},
                        {"Kiq_rad_per_rad", &k.Kiq, 0, 10},
                        {"Kpr_rad_per_rad_s", &k.Kpr, 0, 10},
                        {"Kir_rad_per_rad", &k.Kir, 0, 100},
                        {"k_cr_rad_rad", &k.k_cr, -10, 10}});
  detail::read_numbers(root, "governor",
                       {{"Omega_c_rad_s", &k.Omega_c_rad_s, 10, 1000},
                        {"Kgp_s_rad", &k.Kgp_s_rad, 0, 10},
                        {"Kgi_1_rad", &k.Kgi_1_rad, 0, 10},
                        {"k_ct_1_rad", &k.k_ct_1_rad, -100, 100}});
  detail::read_numbers(root, "ground",
                       {{"takeoff_climb_rate_m_s", &k.takeoff_climb_rate_m_s, 0, 5},
                        {"d_col_landed_rad", &k.d_col_landed_rad, -0.2, 0.2}});
  {
    config::JsonReader s = root.child("load_feedforward");
    k.load_ff_enabled = s.boolean("enabled");
    k.load_ff_gain = s.number_in("gain", 0, 1);
    k.load_ff_filter_time_constant_s = s.number_in("filter_time_constant_s", 0, 10);
    k.load_ff_tilt_uses_load = s.boolean("tilt_uses_load");
    k.load_ff_flap_correction = s.boolean("flap_correction");
    s.done();
  }
  {
    config::JsonReader s = root.child("disturbance_observer");
    k.dob_enabled = s.boolean("enabled");
    k.dob_filter_time_constant_s = s.number_in("filter_time_constant_s", 0.004, 10);
    k.dob_model_time_constant_s = s.number_in("model_time_constant_s", 0, 10);
    k.dob_a_max_m_s2 = s.number_in("a_max_m_s2", 0, 20);
    s.done();
  }
  {
    config::JsonReader s = root.child("command_feedforward");
    k.cmd_ff_enabled = s.boolean("enabled");
    k.cmd_ff_filter_time_constant_s = s.number_in("filter_time_constant_s", 0.004, 10);
    k.cmd_ff_a_max_m_s2 = s.number_in("a_max_m_s2", 0, 20);
    s.done();
  }
  root.done();
  return k;
}
}  // namespace

AdaptationGains adaptation_gains_from_json(const nlohmann::json& j, const std::string& source) {
  return config::rethrow_as<ParamError>([&] {
    config::JsonReader root(j, source);
    return read_adaptation_gains(root);
  });
}

Feedforward feedforward_from_trim(const TrimResult& t, const Environment& env) {
  Feedforward f;
  f.d_col0_rad = t.inputs.d_col_rad;
  f.d_lat0_rad = t.inputs.d_lat_rad;
  f.d_lon0_rad = 0.0;
  f.d_r0_rad = t.inputs.d_r_cmd_rad;
  f.d_t0 = t.inputs.d_t;
  f.phi0_rad = t.phi_rad;
  f.g_m_s2 = env.g_m_s2;
  f.rho_kg_m3 = env.rho_kg_m3;
  return f;
}

AdaptationStage::AdaptationStage(const Params& plant, const AdaptationGains& gains, const Feedforward& ff)
    : plant_(plant),
      k_(gains),
      ff_(ff),
      authority_(thrust_authority(plant, Environment{ff.rho_kg_m3, ff.g_m_s2, Eigen::Vector3d::Zero()}, 0.0,
                                  gains.thrust_reserve)),
      Omega_c_rad_s_(gains.Omega_c_rad_s) {
  reset();
}

void AdaptationStage::reset() {
  I_x_ = I_y_ = I_up_ = I_p_ = I_q_ = I_r_ = I_Omega_ = I_Omega_landed_ = 0.0;
  F_lp_.setZero();
  v_cmd_lp_.setZero();
  v_cmd_lp_primed_ = false;
  dob_v_f_.setZero();
  dob_u_m_.setZero();
  dob_w_f_.setZero();
  dob_d_.setZero();
  dob_primed_ = false;
  last_ = saturate(plant_, ServoInputs{ff_.d_col0_rad, ff_.d_lat0_rad, ff_.d_lon0_rad, ff_.d_r0_rad, ff_.d_t0});
}

void AdaptationStage::pack(double* out) const {
  const double v[kPackedSize] = {I_x_,           I_y_,           I_up_,          I_p_,          I_q_,
                                 I_r_,           I_Omega_,       I_Omega_landed_, F_lp_.x(),     F_lp_.y(),
                                 F_lp_.z(),      v_cmd_lp_.x(),  v_cmd_lp_.y(),  v_cmd_lp_.z(), dob_v_f_.x(),
                                 dob_v_f_.y(),   dob_u_m_.x(),   dob_u_m_.y(),   dob_w_f_.x(),  dob_w_f_.y(),
                                 dob_d_.x(),     dob_d_.y()};
  for (int i = 0; i < kPackedSize; ++i) out[i] = v[i];
}

std::vector<double> AdaptationStage::to_vector() const {
  std::vector<double> v(kPackedSize);
  pack(v.data());
  return v;
}

// Conditional integration of the world-frame horizontal integral. The clamps act per heading-frame
// axis (a_f, theta_d; a_l, phi_d), so the freeze does too: the increment of a sample is split
// into its forward and left parts (e_f dt, e_l dt, which rotated back to W are exactly e_W dt),
// the part along a saturated axis whose error would deepen that clamp is dropped, and the rest
// is rotated to W and added. That freezes precisely the component of the integral that feeds
// the saturated output, while the free axis keeps integrating: a long forward acceleration at
// a_max (forward clamp active) must not stop the lateral integral from cancelling a crosswind,
// which "freeze both when either saturates" would do. The contribution bound of Section 8.5
// (|Kvi I| <= a_max on each axis) is applied as a disc, |Kvi I_W| <= a_max: it is invariant
// under yaw (a turn never clips or changes the integral) and still bounds both heading-frame
// components by a_max.
void AdaptationStage::integrate_horizontal(double c, double s, double e_f, double e_l, double dt, int sat_f, int sat_l) {
  const auto deepens = [](int sat, double err) { return (sat > 0 && err > 0) || (sat < 0 && err < 0); };
  const double dI_f = deepens(sat_f, e_f) ? 0.0 : e_f * dt;
  const double dI_l = deepens(sat_l, e_l) ? 0.0 : e_l * dt;
  I_x_ += c * dI_f - s * dI_l;
  I_y_ += s * dI_f + c * dI_l;
  if (k_.Kvi_1_s2 > 0) {
    const double I_max = k_.a_max_m_s2 / k_.Kvi_1_s2, n = std::hypot(I_x_, I_y_);
    if (n > I_max) {
      I_x_ *= I_max / n;
      I_y_ *= I_max / n;
    }
  }
}

// Disturbance observer (README "Flight fidelity"). a_cmd_w: the clamped horizontal acceleration command of
// this sample in W. With tau_d the filter and tau_m the attitude-response model, all first order
// and discretised exactly at the controller period:
//   u_m  <- the achieved acceleration the model expects:     tau_m u_m' = a_cmd - u_m
//   w    =  u_m + F_load / m                                  (the load acts without lag)
//   v_f, w_f <- v and w low-pass filtered with tau_d
//   d    =  (v - v_f) / tau_d - w_f                           (filtered a_meas minus filtered w)
// (v - v_f) / tau_d is the tau_d-filtered derivative of the measured velocity, so no raw
// derivative is ever taken.
void AdaptationStage::update_observer(const Outputs& y, const Eigen::Vector2d& a_cmd_w, bool hold) {
  const double dt = k_.controller_period_s;
  const Eigen::Vector2d v = y.v_world_m_s.head<2>();
  if (hold || !dob_primed_) {
    dob_v_f_ = v;
    dob_u_m_.setZero();
    dob_w_f_.setZero();
    dob_d_.setZero();
    dob_primed_ = !hold;
    return;
  }
  const double tau_m = k_.dob_model_time_constant_s, tau_d = k_.dob_filter_time_constant_s;
  dob_u_m_ += (tau_m > 0 ? -std::expm1(-dt / tau_m) : 1.0) * (a_cmd_w - dob_u_m_);
  const Eigen::Vector2d w = dob_u_m_ + (k_.load_ff_enabled ? k_.load_ff_gain : 0.0) * F_lp_.head<2>() / plant_.m_kg;
  const double a_d = -std::expm1(-dt / tau_d);
  dob_v_f_ += a_d * (v - dob_v_f_);
  dob_w_f_ += a_d * (w - dob_w_f_);
  dob_d_ = ((v - dob_v_f_) / tau_d - dob_w_f_).cwiseMax(-k_.dob_a_max_m_s2).cwiseMin(k_.dob_a_max_m_s2);
}

// One piece: it follows the cascade of helicopter-model.md Section 8 in its order (the
// feed-forwards, loops 1-5 from velocity to throttle, then the observer and integrator updates
// after the outputs, 8.5), and the integrator updates need the loops' saturation states.
ServoInputs AdaptationStage::update(const VelocityCommand& cmd, const Outputs& y) {
  const double dt = k_.controller_period_s;
  const double g = ff_.g_m_s2;

  // Measured attitude and rates back in the spec's FRD convention (Section 2.3 table).
  const double phi = y.phi_rad;
  const double theta = -y.theta_rad;
  const double p = y.omega_body_rad_s.x(), q = -y.omega_body_rad_s.y(), r = -y.omega_body_rad_s.z();

  // 8.2: heading-frame velocities (forward, left, up), command and measurement alike.
  const double c = std::cos(y.psi_rad), s = std::sin(y.psi_rad);
  const auto to_heading = [&](const Eigen::Vector3d& vw) {
    return Eigen::Vector3d(c * vw.x() + s * vw.y(), -s * vw.x() + c * vw.y(), vw.z());
  };
  const Eigen::Vector3d vH_cmd = to_heading(cmd.v_world_m_s);
  const Eigen::Vector3d vH = to_heading(y.v_world_m_s);
  const double e_f = vH_cmd.x() - vH.x(), e_l = vH_cmd.y() - vH.y(), e_up = vH_cmd.z() - vH.z();
  const double psi_dot_N = -cmd.psi_dot_rad_s;

  // Load-force feed-forward (project addition, README). The measured cable force at the joint
  // is low-pass filtered (first order, exact discretisation at the controller period: fed
  // straight through, the chain's and the pick-up's fast force changes raised the attitude-rate
  // activity in the figure-eight, README) and runs in every sample, landed mode included, so
  // that it is settled when it is applied. Its acceleration -gain F / m cancels the pull: the
  // horizontal part enters a_f, a_l before the clamp, the vertical part the collective law.
  Eigen::Vector3d a_ff_world = Eigen::Vector3d::Zero();
  if (k_.load_ff_enabled) {
    const double tau = k_.load_ff_filter_time_constant_s;
    const double alpha = tau > 0 ? -std::expm1(-dt / tau) : 1.0;
    F_lp_ += alpha * (y.load_force_world_n - F_lp_);
    a_ff_world = -k_.load_ff_gain * F_lp_ / plant_.m_kg;
  }
  // The vertical specific force the rotor carries: g, or with the load's pull g - gain F_z / m,
  // so that the tilt for a horizontal acceleration accounts for the heavier thrust vector.
  const double g_tilt = k_.load_ff_enabled && k_.load_ff_tilt_uses_load
                            ? std::fmax(g - k_.load_ff_gain * F_lp_.z() / plant_.m_kg, 0.5 * g)
                            : g;

  // Flapping that balances the load's moment (project addition, README "Flight fidelity"). In steady flight
  // the hub moment (K_beta + T h_mr) [b1, a1] cancels the moment of the joint force about the CG,
  // l_joint [-F_y, F_x] (FRD, paper eq. 20); the disc is then tilted by [b1, a1] against the
  // fuselage and the thrust by the same angles, so the fuselage attitude that gives the wanted
  // thrust direction is the one for a flap-free rotor minus that tilt: theta_d += l F_x / hub,
  // phi_d -= l F_y / hub (small angles; T = m g_tilt).
  double dphi_flap = 0.0, dtheta_flap = 0.0;
  if (k_.load_ff_enabled && k_.load_ff_flap_correction) {
    const Eigen::Matrix3d R_wb =
        Eigen::Quaterniond(y.q_world_body[0], y.q_world_body[1], y.q_world_body[2], y.q_world_body[3]).toRotationMatrix();
    const Eigen::Vector3d F_flu = R_wb.transpose() * (k_.load_ff_gain * F_lp_);
    const double F_x_frd = F_flu.x(), F_y_frd = -F_flu.y();
    const double hub = plant_.K_beta_N_m_rad + plant_.m_kg * g_tilt * plant_.h_mr_m;
    dtheta_flap = plant_.l_joint_m * F_x_frd / hub;
    dphi_flap = -plant_.l_joint_m * F_y_frd / hub;
  }

  // Command feed-forward (project addition, README "Flight fidelity"): the dirty derivative of the held
  // 60 Hz command. The filter starts at the first command (no derivative of the jump from the
  // zero initial state), runs in landed mode too, and is clamped per axis.
  if (k_.cmd_ff_enabled) {
    if (!v_cmd_lp_primed_) {
      v_cmd_lp_ = cmd.v_world_m_s;
      v_cmd_lp_primed_ = true;
    }
    const double tau = k_.cmd_ff_filter_time_constant_s;
    v_cmd_lp_ += -std::expm1(-dt / tau) * (cmd.v_world_m_s - v_cmd_lp_);
    const Eigen::Vector3d a_cmd = ((cmd.v_world_m_s - v_cmd_lp_) / tau)
                                      .cwiseMax(-k_.cmd_ff_a_max_m_s2)
                                      .cwiseMin(k_.cmd_ff_a_max_m_s2);
    a_ff_world += a_cmd;
  }
  // The disturbance observer's estimate of the last sample enters like a feed-forward.
  if (k_.dob_enabled) a_ff_world.head<2>() -= dob_d_;
  const double a_ff_f = c * a_ff_world.x() + s * a_ff_world.y(), a_ff_l = -s * a_ff_world.x() + c * a_ff_world.y();

  // On the skids the horizontal, attitude and rate integrators cannot act on the motion:
  // freeze them (project addition, README) so that lift-off starts from the feed-forwards.
  const bool hold = y.weight_on_skids;
  landed_ = y.weight_on_skids && cmd.v_world_m_s.z() <= k_.takeoff_climb_rate_m_s;
  if (landed_) {
    // Parked: flat pitch, no cyclic, tail feed-forward for the flat-pitch torque, governor on.
    I_up_ = 0.0;
    dob_primed_ = false;  // the observer restarts at lift-off
    diag_ = AdaptationDiagnostics{};
    ServoInputs out;
    out.d_col_rad = clampd(k_.d_col_landed_rad, -plant_.d_col_max_rad, plant_.d_col_max_rad);
    const double e_O = Omega_c_rad_s_ - y.rotor_speed_rad_s;
    out.d_lat_rad = 0.0;
    out.d_lon_rad = 0.0;
    out.d_r_cmd_rad = clampd(ff_.d_r0_rad + k_.k_cr * (out.d_col_rad - ff_.d_col0_rad), -plant_.d_r_cmd_max_rad,
                             plant_.d_r_cmd_max_rad);
    // The governor integral of the landed mode is its own: the collective feed-forward k_ct is a
    // hover linearisation and misses the flat-pitch torque, and that error must not wind into
    // the flight integral (it would overspeed the rotor at lift-off).
    const double d_t_u = ff_.d_t0 + k_.k_ct_1_rad * (out.d_col_rad - ff_.d_col0_rad) + k_.Kgp_s_rad * e_O +
                         k_.Kgi_1_rad * I_Omega_landed_;
    out.d_t = clampd(d_t_u, 0.0, 1.0);
    integrate(I_Omega_landed_, e_O, dt, sat_of(d_t_u, 0.0, 1.0), 1.0, k_.Kgi_1_rad, 1.0);
    last_ = out;
    return out;
  }

  // 1. Horizontal velocity PI -> acceleration -> attitude. The integral is held in W (I_x_,
  // I_y_: the integral of the world-frame velocity error), because the disturbances it has to
  // cancel (wind drag, cable pull) are fixed in W while the vehicle yaws; an integral held in
  // the heading frame would point the wrong way after a turn and have to rebuild. Its
  // heading-frame components enter the PI, so the loop is unchanged at constant heading.
  const double I_f = c * I_x_ + s * I_y_, I_l = -s * I_x_ + c * I_y_;
  // The clamps: Section 8.3's a_max on the whole sum and att_max on the attitude, or with the
  // authority bound (AdaptationGains) a_max on the PI alone and the rotor's authority for the
  // measured vertical load on the sum and the attitude.
  double a_sum_max = k_.a_max_m_s2, att_max = k_.att_max_rad;
  if (k_.authority_bound) {
    const ThrustAuthority au = authority_for_vertical(authority_, plant_.m_kg, plant_.m_kg * g_tilt);
    a_sum_max = au.a_horizontal_max_m_s2;
    att_max = au.tilt_max_rad;
  }
  const auto pi_part = [&](double pi_u, int& sat) {
    if (!k_.authority_bound) {
      sat = 0;
      return pi_u;
    }
    sat = sat_of(pi_u, -k_.a_max_m_s2, k_.a_max_m_s2);
    return clampd(pi_u, -k_.a_max_m_s2, k_.a_max_m_s2);
  };
  int sat_pi_f = 0, sat_pi_l = 0;
  const double a_f_u = pi_part(k_.Kv_1_s * e_f + k_.Kvi_1_s2 * I_f, sat_pi_f) + a_ff_f;
  const double a_f = clampd(a_f_u, -a_sum_max, a_sum_max);
  const double theta_d_u = -std::atan(a_f / g_tilt) + dtheta_flap;
  const double theta_d = clampd(theta_d_u, -att_max, att_max);
  // a positive forward error raises a_f and lowers theta_d: "high" means a_f (or the PI part)
  // clamped high or theta_d clamped low.
  const int sat_sum_f = sat_pi_f != 0 ? sat_pi_f : sat_of(a_f_u, -a_sum_max, a_sum_max);
  const int sat_f = sat_sum_f - sat_of(theta_d_u, -att_max, att_max);
  const double a_l_u = pi_part(k_.Kv_1_s * e_l + k_.Kvi_1_s2 * I_l, sat_pi_l) + a_ff_l;
  const double a_l = clampd(a_l_u, -a_sum_max, a_sum_max);
  const double phi_d_u = std::atan(-a_l / g_tilt) + ff_.phi0_rad + dphi_flap;
  const double phi_d = clampd(phi_d_u, -att_max, att_max);
  const int sat_sum_l = sat_pi_l != 0 ? sat_pi_l : sat_of(a_l_u, -a_sum_max, a_sum_max);
  const int sat_l = sat_sum_l - sat_of(phi_d_u, -att_max, att_max);
  diag_ = AdaptationDiagnostics{a_f_u, a_l_u, a_f, a_l, a_sum_max, theta_d_u, phi_d_u, att_max,
                                sat_pi_f != 0 || sat_pi_l != 0,
                                a_f != a_f_u || a_l != a_l_u,
                                theta_d != theta_d_u || phi_d != phi_d_u};

  // 2. Climb rate PI (+ the load feed-forward) -> collective.
  const double a_up = k_.Kz_1_s * e_up + k_.Kzi_1_s2 * I_up_ + a_ff_world.z();
  const double cosprod = std::fmax(std::cos(phi) * std::cos(theta), k_.cos_floor);
  const double d_col_u = ff_.d_col0_rad + a_up / (k_.Z_col_m_s2_rad * cosprod);
  const double d_col = clampd(d_col_u, -plant_.d_col_max_rad, plant_.d_col_max_rad);
  diag_.collective_clamped = d_col != d_col_u;

  // 3. Attitude P with the yaw-rate kinematic feed-forward.
  const double p_d = clampd(k_.Kphi_1_s * (phi_d - phi) - psi_dot_N * std::sin(theta), -k_.rate_max_rad_s, k_.rate_max_rad_s);
  const double q_d = clampd(k_.Ktheta_1_s * (theta_d - theta) + psi_dot_N * std::sin(phi) * std::cos(theta),
                            -k_.rate_max_rad_s, k_.rate_max_rad_s);
  const double r_d = clampd(psi_dot_N * std::cos(phi) * std::cos(theta), -k_.r_max_rad_s, k_.r_max_rad_s);

  // 4. Rate PI (the yaw integral is a heading hold) with the collective -> tail feed-forward.
  const double e_p = p_d - p, e_q = q_d - q, e_r = r_d - r;
  const double d_lat_u = ff_.d_lat0_rad + k_.Kpp * e_p + k_.Kip * I_p_;
  const double d_lon_u = ff_.d_lon0_rad + k_.Kpq * e_q + k_.Kiq * I_q_;
  const double d_r_u = ff_.d_r0_rad + k_.k_cr * (d_col - ff_.d_col0_rad) + k_.Kpr * e_r + k_.Kir * I_r_;

  // 5. Governor PI + collective feed-forward -> throttle.
  const double e_O = Omega_c_rad_s_ - y.rotor_speed_rad_s;
  const double d_t_u = ff_.d_t0 + k_.k_ct_1_rad * (d_col - ff_.d_col0_rad) + k_.Kgp_s_rad * e_O + k_.Kgi_1_rad * I_Omega_;

  ServoInputs out;
  out.d_col_rad = d_col;
  out.d_lat_rad = clampd(d_lat_u, -plant_.d_lat_max_rad, plant_.d_lat_max_rad);
  out.d_lon_rad = clampd(d_lon_u, -plant_.d_lon_max_rad, plant_.d_lon_max_rad);
  out.d_r_cmd_rad = clampd(d_r_u, -plant_.d_r_cmd_max_rad, plant_.d_r_cmd_max_rad);
  out.d_t = clampd(d_t_u, 0.0, 1.0);
  diag_.cyclic_clamped = out.d_lat_rad != d_lat_u || out.d_lon_rad != d_lon_u;
  diag_.throttle_clamped = out.d_t != d_t_u;

  // Disturbance observer update (after the outputs, like the integrators). On the skids the
  // ground carries the vehicle: the observer restarts from the measured velocity.
  if (k_.dob_enabled) update_observer(y, Eigen::Vector2d(c * a_f - s * a_l, s * a_f + c * a_l), hold);
  diag_.dob_clamped = k_.dob_enabled && (std::fabs(dob_d_.x()) >= k_.dob_a_max_m_s2 || std::fabs(dob_d_.y()) >= k_.dob_a_max_m_s2);

  // Integrator updates (after the outputs: forward Euler), with anti-windup (8.5).
  if (!hold) {
    integrate_horizontal(c, s, e_f, e_l, dt, sat_f, sat_l);
    integrate(I_p_, e_p, dt, sat_of(d_lat_u, -plant_.d_lat_max_rad, plant_.d_lat_max_rad), 1.0, k_.Kip, plant_.d_lat_max_rad);
    integrate(I_q_, e_q, dt, sat_of(d_lon_u, -plant_.d_lon_max_rad, plant_.d_lon_max_rad), 1.0, k_.Kiq, plant_.d_lon_max_rad);
    integrate(I_r_, e_r, dt, sat_of(d_r_u, -plant_.d_r_cmd_max_rad, plant_.d_r_cmd_max_rad), 1.0, k_.Kir,
              plant_.d_r_cmd_max_rad);
  }
  integrate(I_up_, e_up, dt, sat_of(d_col_u, -plant_.d_col_max_rad, plant_.d_col_max_rad), 1.0, k_.Kzi_1_s2, k_.a_max_m_s2);
  integrate(I_Omega_, e_O, dt, sat_of(d_t_u, 0.0, 1.0), 1.0, k_.Kgi_1_rad, 1.0);

  last_ = out;
  return out;
}

}  // namespace tandem::helicopter
