// tandem_strong_wind_trim: the steady state of the formation at rest in a constant wind, from the
// solvers, not from a run (docs/strong-wind.md). For every wind speed and payload mass:
//   1. the cable/payload static equilibrium in the wind (tandem::cable::hanging_equilibrium, the
//      wind's air friction and drag on every mass) under two joints d apart, the formation's
//      axis along the wind or across it;
//   2. each vehicle's trim (tandem::helicopter::solve_trim) at rest over the ground in that wind,
//      with its joint force as the static load, nose into the wind;
//   3. what the adaptation stage must command in that trim (helicopter-model.md 8.3 and the
//      project's feed-forwards, core README): the heading-frame acceleration a = the stage's
//      attitude law inverted at the trim attitude, its share that the load feed-forward
//      supplies (-F / m) and the rest (the disturbance observer and the PI integral), against
//      the stage's clamps, and the thrust authority of the model (authority.hpp).
// Prints a Markdown table (one row per vehicle and case) on stdout.
//
// With --ramp: the closed loop instead, in one process from the cores (no DDS, no controller):
// both vehicles with their adaptation stages hold station (velocity command -0.5 (p - p_0),
// at most 1 m/s, nose into the wind) under the cable and payload, the formation's axis along
// the wind, while the wind steps through the levels (20 s each). Per level and vehicle: what
// the stage clamped (share of the last 10 s of samples), the drift, the velocity error, and the
// collective, throttle and rotor speed. The authority bound on or off (--authority 1|0).
//
// Usage: tandem_strong_wind_trim [--winds-km-h 0,10,...] [--payloads-kg 1.5,3.0] [--d-m 4]
//        [--gains FILE] [--reserve 0.15] [--ramp 1 --authority 0|1]
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tandem/cable/cable_initial_states.hpp"
#include "tandem/cable/cable_model.hpp"
#include "tandem/cable/cable_params.hpp"
#include "tandem/helicopter/adaptation.hpp"
#include "tandem/helicopter/authority.hpp"
#include "tandem/helicopter/frames.hpp"
#include "tandem/helicopter/trim.hpp"

namespace th = tandem::helicopter;
namespace tc = tandem::cable;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
  return v;
}
}  // namespace

int ramp(const th::Params& P, th::AdaptationGains k, tc::CableParams cp, const std::vector<double>& winds_km_h,
         const std::vector<double>& payloads_kg, double d_m) {
  const double g = cp.gravity_m_s2, rho = cp.air_density_kg_m3;
  const th::Environment calm{rho, g, Eigen::Vector3d::Zero()};
  const th::Feedforward ff = th::feedforward_from_trim(th::solve_trim(P, calm), calm);
  std::printf("| payload [kg] | authority bound | wind [km/h] | vehicle | PI clamped | sum clamped | attitude clamped | collective clamped | throttle clamped | DOB clamped | a_f mean [m/s^2] | clamp of the sum [m/s^2] | drift [m] | |v err| RMS [m/s] | d_col mean [rad] | d_t mean | rotor [rad/s] min |\n");
  std::printf("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (double m_pay : payloads_kg) {
    cp.payload_mass_kg = m_pay;
    tc::CableModel model(cp, "table1.json");
    const Eigen::Vector3d c(0, 0, 30), axis(1, 0, 0);
    const std::array<Eigen::Vector3d, 2> p0 = {c + 0.5 * d_m * axis, c - 0.5 * d_m * axis};
    std::array<th::State, 2> x;
    std::array<th::ServoInputs, 2> u;
    std::array<th::AdaptationStage, 2> st = {th::AdaptationStage(P, k, ff), th::AdaptationStage(P, k, ff)};
    std::array<Eigen::Vector3d, 2> load = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    std::array<Eigen::Vector3d, 2> joints;
    for (int i = 0; i < 2; ++i) {
      const th::InitialCondition ic = th::initial_state_hover_trim(P, calm, p0[i], kPi);
      x[i] = ic.state;
      u[i] = ic.inputs;
      joints[i] = th::joint_state_world(P, x[i]).p_world_m;
    }
    tc::CableState cs = tc::hanging_equilibrium(model, joints);
    th::HookInput hook;
    hook.attached = true;
    hook.spring = tc::spring_params(cp);
    tandem::physics::WindField field;
    int64_t t_ns = 0;
    constexpr int64_t kStepNs = 1000000;
    constexpr int kLevelSteps = 20000, kStatSteps = 10000;
    for (double w_kmh : winds_km_h) {
      const Eigen::Vector3d wind(w_kmh / 3.6, 0, 0);
      field.windows = {{0, INT64_MAX, wind}};
      struct Stat {
        int n = 0, pi = 0, sum = 0, att = 0, col = 0, thr = 0, dob = 0;
        double a_f = 0, a_max = 0, v2 = 0, dcol = 0, dt = 0, rotor_min = 1e9;
      };
      std::array<Stat, 2> S;
      bool blown = false;
      for (int s = 0; s < kLevelSteps && !blown; ++s) {
        std::array<tandem::physics::PointState, 2> js;
        for (int i = 0; i < 2; ++i) {
          const th::Outputs y = th::world_outputs(P, x[i], load[i]);
          th::VelocityCommand cmd;
          const Eigen::Vector3d e = y.p_world_m - p0[i];
          cmd.v_world_m_s = -0.5 * e;
          if (cmd.v_world_m_s.norm() > 1.0) cmd.v_world_m_s.normalize();
          if (th::AdaptationStage::runs_on_step(t_ns / kStepNs)) u[i] = st[i].update(cmd, y);
          if (e.norm() > 50.0) blown = true;
          if (s >= kLevelSteps - kStatSteps && th::AdaptationStage::runs_on_step(t_ns / kStepNs)) {
            const th::AdaptationDiagnostics& dg = st[i].diagnostics();
            Stat& q = S[i];
            ++q.n;
            q.pi += dg.pi_clamped;
            q.sum += dg.acceleration_clamped;
            q.att += dg.attitude_clamped;
            q.col += dg.collective_clamped;
            q.thr += dg.throttle_clamped;
            q.dob += dg.dob_clamped;
            q.a_f += dg.a_f;
            q.a_max += dg.a_sum_max;
            q.v2 += (cmd.v_world_m_s - y.v_world_m_s).squaredNorm();
            q.dcol += u[i].d_col_rad;
            q.dt += u[i].d_t;
            q.rotor_min = std::fmin(q.rotor_min, y.rotor_speed_rad_s);
          }
          js[i] = th::joint_state_world(P, x[i]);
        }
        for (int i = 0; i < 2; ++i) {
          hook.node1_world = cs.point(cs.node_index(i, 1));
          const th::Environment env{rho, g, wind};
          const th::StepResult r = th::step(P, x[i], u[i], env, hook, 1e-3);
          x[i] = r.state;
          load[i] = r.load_force_world_n;
        }
        model.step(cs, js, field, t_ns, kStepNs);
        t_ns += kStepNs;
      }
      for (int i = 0; i < 2 && S[0].n > 0; ++i) {
        const Stat& q = S[i];
        const double n = std::max(q.n, 1);
        const double drift = (th::world_outputs(P, x[i]).p_world_m - p0[i]).norm();
        std::printf("| %.1f | %s | %.0f | %d | %.0f %% | %.0f %% | %.0f %% | %.0f %% | %.0f %% | %.0f %% | %.2f | %.2f | %.2f | %.3f | %.4f | %.3f | %.1f |\n",
                    m_pay, k.authority_bound ? "on" : "off", w_kmh, i + 1, 100 * q.pi / n, 100 * q.sum / n,
                    100 * q.att / n, 100 * q.col / n, 100 * q.thr / n, 100 * q.dob / n, q.a_f / n, q.a_max / n, drift,
                    std::sqrt(q.v2 / n), q.dcol / n, q.dt / n, q.rotor_min);
      }
      if (blown) {
        std::printf("| %.1f | %s | %.0f | - | blown away: a vehicle more than 50 m from its station; the ramp stops |\n", m_pay,
                    k.authority_bound ? "on" : "off", w_kmh);
        break;
      }
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  std::vector<double> winds_km_h = {0, 10, 20, 30, 35, 40, 45, 50, 55, 60};
  std::vector<double> payloads_kg = {1.5, 3.0};
  double d_m = 4.0, reserve = 0.15;
  int ramp_mode = 0, authority = -1;
  std::string gains_path = th::default_adaptation_gains_path();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--winds-km-h") winds_km_h = parse_list(v);
    else if (a == "--payloads-kg") payloads_kg = parse_list(v);
    else if (a == "--d-m") d_m = std::stod(v);
    else if (a == "--gains") gains_path = v;
    else if (a == "--reserve") reserve = std::stod(v);
    else if (a == "--ramp") ramp_mode = std::stoi(v);
    else if (a == "--authority") authority = std::stoi(v);
    else {
      std::cerr << "unknown option " << a << "\n";
      return 1;
    }
  }
  const th::Params P = th::load_params(th::default_params_path());
  th::AdaptationGains k = th::load_adaptation_gains(gains_path);
  if (authority >= 0) k.authority_bound = authority != 0;
  k.thrust_reserve = reserve;
  tc::CableParams cp = tc::load_cable_params_file(std::string(TANDEM_CABLE_PARAMS_FILE));
  if (ramp_mode) return ramp(P, k, cp, winds_km_h, payloads_kg, d_m);
  const double g = cp.gravity_m_s2, rho = cp.air_density_kg_m3;
  const th::Environment calm{rho, g, Eigen::Vector3d::Zero()};
  const th::TrimResult hover = th::solve_trim(P, calm);
  const double phi0 = hover.phi_rad;

  {
    const th::ThrustAuthority a0 = th::thrust_authority(P, calm, 0.0, 0.0);
    std::printf("Thrust limits of the model: C_T,max %.1f N, full collective in hover inflow %.1f N (hover trim %.1f N, "
                "weight %.1f N); engine %.0f W.\n\n",
                a0.thrust_ct_max_n, a0.thrust_full_collective_n, hover.diag.T_mr_N, P.m_kg * g, P.P_max_W);
  }
  std::printf("| payload [kg] | formation | wind [km/h] | vehicle | cable angle [deg] | F_h, F_down [N] | trim phi, theta [deg] | tilt [deg] | d_col [rad] | d_lon, d_lat [rad] | P required [W] (max %.0f) | trim | a_f, a_l [m/s^2] | load ff [m/s^2] | rest (DOB + PI) [m/s^2] | within a_max %.1f (spec 8.4) | within att_max %.0f deg (spec 8.4) | rest within the DOB clamp %.1f | authority a_h,max [m/s^2] (reserve %.2f) |\n",
              P.P_max_W, k.a_max_m_s2, k.att_max_rad * kDeg, k.dob_a_max_m_s2, reserve);
  std::printf("|---:|---|---:|---:|---:|---|---|---:|---:|---|---:|---|---|---:|---:|---|---|---|---:|\n");
  for (double m_pay : payloads_kg) {
    cp.payload_mass_kg = m_pay;
    const tc::CableModel model(cp, "table1.json");
    for (int along = 1; along >= 0; --along) {
      for (double w_kmh : winds_km_h) {
        const double w = w_kmh / 3.6;
        tandem::physics::WindField field;
        field.windows.push_back({0, INT64_MAX, Eigen::Vector3d(w, 0, 0)});
        // Vehicle 1 ahead (downwind when along the wind: the formation flies with the wind at
        // its back, the worst case for the vehicle behind is the mirror image).
        const Eigen::Vector3d axis = along ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 1, 0);
        const Eigen::Vector3d c(0, 0, 30);
        const std::array<Eigen::Vector3d, 2> cg = {c + 0.5 * d_m * axis, c - 0.5 * d_m * axis};
        std::array<Eigen::Vector3d, 2> joints = {cg[0] - Eigen::Vector3d(0, 0, P.l_joint_m),
                                                 cg[1] - Eigen::Vector3d(0, 0, P.l_joint_m)};
        tc::EquilibriumOptions opt;
        opt.wind = &field;
        opt.force_tolerance_n = 1e-7;
        tc::EquilibriumReport rep;
        tc::CableState st;
        try {
          st = tc::hanging_equilibrium(model, joints, opt, &rep);
        } catch (const std::exception& e) {
          std::printf("| %.1f | %s | %.0f | - | cable equilibrium failed: %s |\n", m_pay, along ? "along" : "across",
                      w_kmh, e.what());
          continue;
        }
        const Eigen::Vector3d pp = st.p_world_m(st.payload_index());
        const Eigen::Vector3d mid = 0.5 * (joints[0] + joints[1]);
        for (int i = 0; i < 2; ++i) {
          const tc::JointForce jf = model.joint_force(st, i, {joints[i], Eigen::Vector3d::Zero()}, 0);
          const Eigen::Vector3d F = jf.f_world_n;  // the load's pull on vehicle i (W)
          // Cable angle: the payload's line from the joints' midpoint, from the vertical.
          const Eigen::Vector3d r = pp - mid;
          const double cable_deg = std::atan2(std::hypot(r.x(), r.y()), -r.z()) * kDeg;
          th::TrimRequest req;
          req.load_force_world_n = F;
          req.psi_world_rad = kPi;  // nose into the wind (the wind blows along +x)
          req.p_world_m = cg[i];
          const th::Environment env{rho, g, Eigen::Vector3d(w, 0, 0)};
          // Trim with the limits lifted (engine power, collective and cyclic range, C_T clamp),
          // then check the solution against them: a clamped input makes the trim equations
          // degenerate (a flat direction), and a trim on that flat is not a flyable margin.
          th::Params U = P;
          U.P_max_W = 1e5;
          U.d_col_max_rad = U.d_lat_max_rad = U.d_lon_max_rad = 0.5;
          U.C_T_max = 0.05;
          const th::TrimResult t = th::solve_trim(U, env, req);
          const double P_req_W = U.P_idle_W + (U.P_max_W - U.P_idle_W) * t.inputs.d_t;
          // The trim attitude in W/FLU: the stage's measured phi, theta (Outputs convention).
          const th::Outputs y = th::world_outputs(P, t.state, F);
          const double tilt = std::acos(std::cos(y.phi_rad) * std::cos(y.theta_rad));
          const bool inputs_ok = std::fabs(t.inputs.d_col_rad) <= P.d_col_max_rad &&
                                 std::fabs(t.inputs.d_lat_rad) <= P.d_lat_max_rad &&
                                 std::fabs(t.inputs.d_lon_rad) <= P.d_lon_max_rad &&
                                 std::fabs(t.inputs.d_r_cmd_rad) <= P.d_r_cmd_max_rad && P_req_W <= P.P_max_W;
          const bool ct_ok = std::fabs(t.diag.C_T) <= P.C_T_max;
          const bool feasible = t.converged && inputs_ok && ct_ok;
          // Invert the stage's attitude law (adaptation.cpp, loop 1) at the trim attitude: the
          // heading-frame accelerations a_f, a_l it must command to hold it.
          const double cps = std::cos(y.psi_rad), sps = std::sin(y.psi_rad);
          const double g_tilt = std::fmax(g - F.z() / P.m_kg, 0.5 * g);
          const Eigen::Matrix3d R_wb =
              Eigen::Quaterniond(y.q_world_body[0], y.q_world_body[1], y.q_world_body[2], y.q_world_body[3])
                  .toRotationMatrix();
          const Eigen::Vector3d F_flu = R_wb.transpose() * F;
          const double hub = P.K_beta_N_m_rad + P.m_kg * g_tilt * P.h_mr_m;
          const double dtheta_flap = P.l_joint_m * F_flu.x() / hub;
          const double dphi_flap = -P.l_joint_m * (-F_flu.y()) / hub;
          const double theta_frd = -y.theta_rad, phi = y.phi_rad;
          const double a_f = -std::tan(theta_frd - dtheta_flap) * g_tilt;
          const double a_l = -std::tan(phi - phi0 - dphi_flap) * g_tilt;
          const Eigen::Vector2d F_h_heading(cps * F.x() + sps * F.y(), -sps * F.x() + cps * F.y());
          const Eigen::Vector2d a_load = -F_h_heading / P.m_kg;
          const Eigen::Vector2d a_rest = Eigen::Vector2d(a_f, a_l) - a_load;
          const th::ThrustAuthority au = th::thrust_authority(P, calm, -F.z(), reserve);
          const auto ok = [](bool b) { return b ? "ok" : "**exceeded**"; };
          std::printf("| %.1f | %s | %.0f | %d | %.1f | %.1f, %.1f | %.1f, %.1f | %.1f | %.4f | %.4f, %.4f | %.0f | %s | %.2f, %.2f | %.2f | %.2f, %.2f | %s | %s | %s | %.1f |\n",
                      m_pay, along ? "along" : "across", w_kmh, i + 1, cable_deg, std::hypot(F.x(), F.y()), -F.z(),
                      y.phi_rad * kDeg, y.theta_rad * kDeg, tilt * kDeg, t.inputs.d_col_rad, t.inputs.d_lon_rad,
                      t.inputs.d_lat_rad, P_req_W, feasible ? "feasible" : "**infeasible**", a_f,
                      a_l, a_load.norm(), a_rest.x(), a_rest.y(),
                      ok(std::fabs(a_f) <= k.a_max_m_s2 && std::fabs(a_l) <= k.a_max_m_s2),
                      ok(std::fabs(theta_frd) <= k.att_max_rad && std::fabs(phi) <= k.att_max_rad),
                      ok(std::fabs(a_rest.x()) <= k.dob_a_max_m_s2 && std::fabs(a_rest.y()) <= k.dob_a_max_m_s2),
                      au.a_horizontal_max_m_s2);
        }
      }
    }
  }
  return 0;
}
