#include "tandem/cable/cable_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tandem::cable {

using tandem::physics::extrapolate;
using tandem::physics::spring_damper_force_on_a;

CableModel::CableModel(const CableParams& prm, const std::string& source)
    : prm_(prm), derived_(derive(prm, source)), spring_(spring_params(prm)) {
  const Eigen::Index n = 6 * derived_.mass_count;
  y_stage_.resize(n);
  k1_.resize(n);
  k2_.resize(n);
  k3_.resize(n);
  k4_.resize(n);
}

void CableModel::check_state(const CableState& state, const char* who) const {
  if (state.masses_per_cable != prm_.masses_per_cable || state.flat.size() != 6 * derived_.mass_count) {
    throw std::invalid_argument(std::string(who) + ": state has " + std::to_string(state.masses_per_cable) +
                                " masses per cable and " + std::to_string(state.flat.size()) +
                                " numbers; the model has " + std::to_string(prm_.masses_per_cable) + " (" +
                                std::to_string(6 * derived_.mass_count) + " numbers)");
  }
}

void CableModel::accelerations(const double* p_world_m, const double* v_world_m_s, const JointStates& joints,
                               const WindField& wind, int64_t t_ns, double* a_world_m_s2,
                               std::array<Eigen::Vector3d, kCableCount>* force_on_joints) const {
  const int n_per = prm_.masses_per_cable;
  const int n_mass = derived_.mass_count;
  const int payload = 2 * n_per;
  using CMap = Eigen::Map<const Eigen::Vector3d>;
  using Map = Eigen::Map<Eigen::Vector3d>;

  // Accumulate forces in a (divided by the mass at the end). Fixed order: cable 0's springs
  // from the joint down, then cable 1's, then per mass gravity, air, ground.
  for (int i = 0; i < 3 * n_mass; ++i) a_world_m_s2[i] = 0.0;

  for (int c = 0; c < kCableCount; ++c) {
    const int first = c * n_per;
    // Hook spring: a = joint, b = node 1.
    {
      const PointState node1{CMap(p_world_m + 3 * first), CMap(v_world_m_s + 3 * first)};
      const Eigen::Vector3d f = hook_force_on_joint(spring_, joints[c], node1);
      Map(a_world_m_s2 + 3 * first) -= f;
      if (force_on_joints) (*force_on_joints)[c] = f;
    }
    // Springs node j -> node j+1, and node N -> payload.
    for (int j = 0; j < n_per; ++j) {
      const int ia = first + j;
      const int ib = (j + 1 < n_per) ? ia + 1 : payload;
      const Eigen::Vector3d f = spring_damper_force_on_a(spring_, CMap(p_world_m + 3 * ia), CMap(v_world_m_s + 3 * ia),
                                                         CMap(p_world_m + 3 * ib), CMap(v_world_m_s + 3 * ib));
      Map(a_world_m_s2 + 3 * ia) += f;
      Map(a_world_m_s2 + 3 * ib) -= f;
    }
  }

  const DerivedConstants& d = derived_;
  // The wind's time dependence once per evaluation; only a shelter makes it depend on the mass.
  const Eigen::Vector3d wind_now_m_s = wind.uniform_at(t_ns);
  const bool sheltered = !wind.shelters.empty();
  for (int i = 0; i < n_mass; ++i) {
    const bool is_payload = (i == payload);
    const double m = is_payload ? prm_.payload_mass_kg : prm_.link_mass_kg;
    const CMap p(p_world_m + 3 * i);
    const CMap v(v_world_m_s + 3 * i);
    Map f(a_world_m_s2 + 3 * i);

    f.z() -= m * prm_.gravity_m_s2;

    // Air friction and drag on the air-relative velocity (eq. 21, wind at this mass).
    const Eigen::Vector3d v_rel = sheltered ? Eigen::Vector3d(v - wind.shelter_factor(p) * wind_now_m_s)
                                            : Eigen::Vector3d(v - wind_now_m_s);
    const double c_air = is_payload ? d.payload_air_friction_n_s_m : prm_.air_friction_n_s_m;
    const double drag = is_payload ? d.payload_drag_factor_kg_m : d.link_drag_factor_kg_m;
    f -= c_air * v_rel;
    f -= (drag * v_rel.norm()) * v_rel;

    // Ground: repulsion up, friction on the horizontal velocity, absorption while moving down.
    const double depth_m = prm_.ground_height_m - p.z();
    if (depth_m > 0.0) {
      const double k_g = is_payload ? d.payload_ground_repulsion_n_m : prm_.ground_repulsion_n_m;
      const double c_gf = is_payload ? d.payload_ground_friction_n_s_m : prm_.ground_friction_n_s_m;
      const double c_ga = is_payload ? d.payload_ground_absorption_n_s_m : prm_.ground_absorption_n_s_m;
      f.z() += k_g * depth_m;
      f.x() -= c_gf * v.x();
      f.y() -= c_gf * v.y();
      if (v.z() < 0.0) f.z() -= c_ga * v.z();
    }

    f /= m;
  }
}

namespace {
void check_joints(const JointStates& joints, int64_t t_ns, const char* which) {
  for (int c = 0; c < kCableCount; ++c) {
    if (!joints[c].p_world_m.allFinite() || !joints[c].v_world_m_s.allFinite()) {
      throw std::invalid_argument("CableModel::step at t_ns=" + std::to_string(t_ns) + ": " + which + " joint " +
                                  std::to_string(c) + " state is not finite");
    }
  }
}

/// Cubic Hermite midpoint of a joint between its states at t and t + h: the exact midpoint of
/// any trajectory that is a cubic over the step.
PointState hermite_midpoint(const PointState& a, const PointState& b, double h_s) {
  return {0.5 * (a.p_world_m + b.p_world_m) + (h_s / 8.0) * (a.v_world_m_s - b.v_world_m_s),
          (1.5 / h_s) * (b.p_world_m - a.p_world_m) - 0.25 * (a.v_world_m_s + b.v_world_m_s)};
}
}  // namespace

StepOutputs CableModel::step(CableState& state, const JointStates& joints_at_t, const WindField& wind, int64_t t_ns,
                             int64_t dt_ns) {
  check_step(state, dt_ns);
  check_joints(joints_at_t, t_ns, "the");
  const double h_s = static_cast<double>(dt_ns) / 1e9;
  const double half_s = static_cast<double>(dt_ns / 2) / 1e9;
  const JointStates joints_half = {extrapolate(joints_at_t[0], half_s), extrapolate(joints_at_t[1], half_s)};
  const JointStates joints_end = {extrapolate(joints_at_t[0], h_s), extrapolate(joints_at_t[1], h_s)};
  return rk4(state, joints_at_t, joints_half, joints_end, wind, t_ns, dt_ns);
}

StepOutputs CableModel::step_sequential(CableState& state, const JointStates& joints_at_t,
                                        const JointStates& joints_at_t_next, const WindField& wind, int64_t t_ns,
                                        int64_t dt_ns) {
  check_step(state, dt_ns);
  check_joints(joints_at_t, t_ns, "the");
  check_joints(joints_at_t_next, t_ns, "the next");
  const double h_s = static_cast<double>(dt_ns) / 1e9;
  const JointStates joints_half = {hermite_midpoint(joints_at_t[0], joints_at_t_next[0], h_s),
                                   hermite_midpoint(joints_at_t[1], joints_at_t_next[1], h_s)};
  return rk4(state, joints_at_t, joints_half, joints_at_t_next, wind, t_ns, dt_ns);
}

void CableModel::check_step(const CableState& state, int64_t dt_ns) const {
  check_state(state, "CableModel::step");
  if (dt_ns <= 0 || dt_ns % 2 != 0) {
    throw std::invalid_argument("CableModel::step: dt_ns must be positive and even, got " + std::to_string(dt_ns));
  }
}

StepOutputs CableModel::rk4(CableState& state, const JointStates& joints_at_t, const JointStates& joints_half,
                            const JointStates& joints_end, const WindField& wind, int64_t t_ns, int64_t dt_ns) {
  const Eigen::Index n3 = 3 * derived_.mass_count;
  const int64_t half_ns = dt_ns / 2;
  const double h_s = static_cast<double>(dt_ns) / 1e9;
  const double half_s = static_cast<double>(half_ns) / 1e9;

  // Derivative of y = [p; v]: [v; a].
  auto deriv = [&](const Eigen::VectorXd& y, const JointStates& joints, int64_t t_stage_ns, Eigen::VectorXd& dy,
                   std::array<Eigen::Vector3d, kCableCount>* f_joint) {
    dy.head(n3) = y.tail(n3);
    accelerations(y.data(), y.data() + n3, joints, wind, t_stage_ns, dy.data() + n3, f_joint);
  };

  StepOutputs out;
  std::array<Eigen::Vector3d, kCableCount> f_start;
  Eigen::VectorXd& y = state.flat;

  // Classic RK4. Stage 1 uses the exchanged joint states as given (tau = 0, no
  // extrapolation arithmetic), so its joint force is bit-identical to hook_force_on_joint().
  deriv(y, joints_at_t, t_ns, k1_, &f_start);
  y_stage_ = y + half_s * k1_;
  deriv(y_stage_, joints_half, t_ns + half_ns, k2_, nullptr);
  y_stage_ = y + half_s * k2_;
  deriv(y_stage_, joints_half, t_ns + half_ns, k3_, nullptr);
  y_stage_ = y + h_s * k3_;
  deriv(y_stage_, joints_end, t_ns + dt_ns, k4_, nullptr);
  y += (h_s / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);

  if (!y.allFinite()) {
    throw std::runtime_error("CableModel::step from t_ns=" + std::to_string(t_ns) +
                             ": the cable state became non-finite");
  }

  out.t_ns = t_ns + dt_ns;
  for (int c = 0; c < kCableCount; ++c) {
    out.hook[c] = state.point(state.node_index(c, 1));
    out.joint_force_at_start[c] = JointForce{t_ns, f_start[c], f_start[c].norm()};
    out.joint_force_at_end[c] = joint_force(state, c, joints_end[c], out.t_ns);
  }
  out.payload = state.point(state.payload_index());
  out.payload_on_ground = payload_on_ground(state);
  return out;
}

JointForce CableModel::joint_force(const CableState& state, int cable, const PointState& joint, int64_t t_ns) const {
  check_state(state, "CableModel::joint_force");
  if (cable < 0 || cable >= kCableCount) {
    throw std::invalid_argument("CableModel::joint_force: cable index " + std::to_string(cable) + " out of range");
  }
  const Eigen::Vector3d f = hook_force_on_joint(spring_, joint, state.point(state.node_index(cable, 1)));
  return JointForce{t_ns, f, f.norm()};
}

bool CableModel::payload_on_ground(const CableState& state) const {
  return state.p_world_m(state.payload_index()).z() < prm_.ground_height_m;
}

double CableModel::mechanical_energy_j(const CableState& state, const JointStates& joints) const {
  check_state(state, "CableModel::mechanical_energy_j");
  using tandem::physics::spring_potential_energy_j;
  const int n_per = prm_.masses_per_cable;
  const int payload = state.payload_index();
  double e = 0.0;
  for (int c = 0; c < kCableCount; ++c) {
    const int first = state.node_index(c, 1);
    e += spring_potential_energy_j(spring_, joints[c].p_world_m, state.p_world_m(first));
    for (int j = 0; j < n_per; ++j) {
      const int ia = first + j;
      const int ib = (j + 1 < n_per) ? ia + 1 : payload;
      e += spring_potential_energy_j(spring_, state.p_world_m(ia), state.p_world_m(ib));
    }
  }
  for (int i = 0; i < state.mass_count(); ++i) {
    const bool is_payload = (i == payload);
    const double m = mass_kg(i);
    const Eigen::Vector3d p = state.p_world_m(i);
    e += 0.5 * m * state.v_world_m_s(i).squaredNorm();
    e += m * prm_.gravity_m_s2 * (p.z() - prm_.ground_height_m);
    const double depth_m = prm_.ground_height_m - p.z();
    if (depth_m > 0.0) {
      const double k_g = is_payload ? derived_.payload_ground_repulsion_n_m : prm_.ground_repulsion_n_m;
      e += 0.5 * k_g * depth_m * depth_m;
    }
  }
  return e;
}

std::array<std::vector<Eigen::Vector3d>, kCableCount> viewing_polylines(const CableState& state,
                                                                        const JointStates& joints) {
  std::array<std::vector<Eigen::Vector3d>, kCableCount> lines;
  for (int c = 0; c < kCableCount; ++c) {
    std::vector<Eigen::Vector3d>& l = lines[c];
    l.reserve(state.masses_per_cable + 2);
    l.push_back(joints[c].p_world_m);
    for (int j = 1; j <= state.masses_per_cable; ++j) l.push_back(state.p_world_m(state.node_index(c, j)));
    l.push_back(state.p_world_m(state.payload_index()));
  }
  return lines;
}

}  // namespace tandem::cable
