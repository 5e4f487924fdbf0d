#include "tandem/cable/cable_model.hpp"

#include "cable_kernels.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tandem::cable {

using tandem::physics::extrapolate;
using tandem::physics::spring_damper_force_on_a;

CableModel::CableModel(const CableParams& prm, const std::string& source)
    : prm_(prm), derived_(derive(prm, source)), spring_(spring_params(prm)) {
  const int n = derived_.mass_count;
  const int payload = 2 * prm_.masses_per_cable;
  for (int i = 0; i < n; ++i) {
    const bool is_payload = (i == payload);
    const double m = is_payload ? prm_.payload_mass_kg : prm_.link_mass_kg;
    mass_kg_.push_back(m);
    weight_n_.push_back(m * prm_.gravity_m_s2);
    air_friction_.push_back(is_payload ? derived_.payload_air_friction_n_s_m : prm_.air_friction_n_s_m);
    drag_factor_.push_back(is_payload ? derived_.payload_drag_factor_kg_m : derived_.link_drag_factor_kg_m);
    ground_repulsion_.push_back(is_payload ? derived_.payload_ground_repulsion_n_m : prm_.ground_repulsion_n_m);
    ground_friction_.push_back(is_payload ? derived_.payload_ground_friction_n_s_m : prm_.ground_friction_n_s_m);
    ground_absorption_.push_back(is_payload ? derived_.payload_ground_absorption_n_s_m : prm_.ground_absorption_n_s_m);
  }
  for (auto* v : {&y0_, &s1_, &s2_, &s3_, &y1_}) v->assign(6 * n, 0.0);
  for (auto* v : {&a1_, &a2_, &a3_, &a4_}) v->assign(3 * n, 0.0);
  scratch_.size_for(prm_.masses_per_cable, n);
}

void CableModel::Scratch::size_for(int masses_per_cable, int mass_count) {
  f.assign(static_cast<std::size_t>(kCableCount) * 3 * (masses_per_cable + 1), 0.0);
  shelter.assign(mass_count, 1.0);
}

void CableModel::check_state(const CableState& state, const char* who) const {
  if (state.masses_per_cable != prm_.masses_per_cable || state.flat.size() != 6 * derived_.mass_count) {
    throw std::invalid_argument(std::string(who) + ": state has " + std::to_string(state.masses_per_cable) +
                                " masses per cable and " + std::to_string(state.flat.size()) +
                                " numbers; the model has " + std::to_string(prm_.masses_per_cable) + " (" +
                                std::to_string(6 * derived_.mass_count) + " numbers)");
  }
}

namespace {

/// [x(n), y(n), z(n)] from n points [x, y, z] (and back): the layout the per-element loops
/// below vectorise over.
void to_soa(const double* aos, int n, double* soa) {
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) soa[d * n + i] = aos[3 * i + d];
}
void to_aos(const double* soa, int n, double* aos) {
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) aos[3 * i + d] = soa[d * n + i];
}

}  // namespace

void CableModel::accelerations(const double* p_world_m, const double* v_world_m_s, const JointStates& joints,
                               const WindField& wind, int64_t t_ns, double* a_world_m_s2,
                               std::array<Eigen::Vector3d, kCableCount>* force_on_joints) const {
  const int n = derived_.mass_count;
  std::vector<double> p(3 * n), v(3 * n), a(3 * n);
  Scratch scratch;
  scratch.size_for(prm_.masses_per_cable, n);
  to_soa(p_world_m, n, p.data());
  to_soa(v_world_m_s, n, v.data());
  accelerations_soa(p.data(), v.data(), joints, wind, t_ns, a.data(), scratch, force_on_joints);
  to_aos(a.data(), n, a_world_m_s2);
}

// The force laws, element by element, in this fixed order (each step one rounded operation
// per element, as the Eigen expressions of the laws evaluate them):
//   springs (tandem::physics::spring_damper_force_on_a), cable 0 from the joint down, then
//   cable 1: F_j on the "a" end of spring j (j = 0: joint -> node 1, the hook spring; j = N:
//   node N -> payload);
//   per mass, from a = 0: node m of a cable gets (0 - F_{m-1}) + F_m, the payload
//   (0 - F_N of cable 0) - F_N of cable 1; then a_z - m g; v_rel = v - w (w = s(p) w_uniform
//   in a shelter); a - c_air v_rel; a - (drag |v_rel|) v_rel with |v_rel| =
//   sqrt((x^2 + y^2) + z^2); below the ground a_z + k_g depth, a_x - c_gf v_x, a_y - c_gf v_y,
//   and moving down a_z - c_ga v_z; finally a / m.
// The loops carry no dependence from one element to the next, so the compiler may run them
// several elements at a time without changing any element's result.
void CableModel::accelerations_soa(const double* p, const double* v, const JointStates& joints, const WindField& wind,
                                   int64_t t_ns, double* a, Scratch& scratch,
                                   std::array<Eigen::Vector3d, kCableCount>* force_on_joints) const {
  const int n_per = prm_.masses_per_cable;
  const int n = derived_.mass_count;
  const int payload = 2 * n_per;
  const double *px = p, *py = p + n, *pz = p + 2 * n;
  const double *vx = v, *vy = v + n, *vz = v + 2 * n;
  double *ax = a, *ay = a + n, *az = a + 2 * n;
  const auto point = [&](int i) {
    return PointState{Eigen::Vector3d(px[i], py[i], pz[i]), Eigen::Vector3d(vx[i], vy[i], vz[i])};
  };
  const int n_springs = n_per + 1;
  const kernels::Kernels& k = kernels::best();
  const kernels::SpringLaw law{-spring_.c_n_s_m, spring_.k_n_m, spring_.rest_length_m, spring_.tension_only};

  for (int c = 0; c < kCableCount; ++c) {
    const int first = c * n_per;
    double* fx = scratch.f.data() + static_cast<std::size_t>(3 * n_springs * c);
    double* fy = fx + n_springs;
    double* fz = fy + n_springs;
    const auto store = [&](int j, const Eigen::Vector3d& f) {
      fx[j] = f.x();
      fy[j] = f.y();
      fz[j] = f.z();
    };
    // Spring 0, the hook spring: a = joint, b = node 1.
    const Eigen::Vector3d f_hook = hook_force_on_joint(spring_, joints[c], point(first));
    store(0, f_hook);
    if (force_on_joints) (*force_on_joints)[c] = f_hook;
    // Springs 1 .. N-1: a = node j, b = node j + 1.
    k.chain_springs(law, n_per - 1, px + first, py + first, pz + first, vx + first, vy + first, vz + first, fx + 1,
                    fy + 1, fz + 1);
    // Spring N: a = node N, b = the payload.
    const PointState last = point(first + n_per - 1), load = point(payload);
    store(n_per, spring_damper_force_on_a(spring_, last.p_world_m, last.v_world_m_s, load.p_world_m, load.v_world_m_s));
    // Node m (1..N) between springs m - 1 and m.
    for (int d = 0; d < 3; ++d) {
      const double* __restrict f = fx + d * n_springs;
      double* __restrict acc = a + d * n + first;
      for (int m = 1; m <= n_per; ++m) acc[m - 1] = (0.0 - f[m - 1]) + f[m];
    }
  }
  {
    const double* f0 = scratch.f.data();
    const double* f1 = f0 + 3 * n_springs;
    for (int d = 0; d < 3; ++d) a[d * n + payload] = (0.0 - f0[d * n_springs + n_per]) - f1[d * n_springs + n_per];
  }

  // The wind's time dependence once per evaluation; only a shelter makes it depend on the mass.
  const Eigen::Vector3d wind_m_s = wind.uniform_at(t_ns);
  const kernels::MassTerms terms{mass_kg_.data(),
                                 weight_n_.data(),
                                 air_friction_.data(),
                                 drag_factor_.data(),
                                 ground_repulsion_.data(),
                                 ground_friction_.data(),
                                 ground_absorption_.data(),
                                 prm_.ground_height_m,
                                 {wind_m_s.x(), wind_m_s.y(), wind_m_s.z()}};
  double* shelter = nullptr;
  if (!wind.shelters.empty()) {
    shelter = scratch.shelter.data();
    for (int i = 0; i < n; ++i) shelter[i] = wind.shelter_factor(Eigen::Vector3d(px[i], py[i], pz[i]));
  }
  k.mass_terms(terms, n, shelter, pz, vx, vy, vz, ax, ay, az);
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
  const int n = derived_.mass_count;
  const int n3 = 3 * n;
  const int64_t half_ns = dt_ns / 2;
  const double h_s = static_cast<double>(dt_ns) / 1e9;
  const double half_s = static_cast<double>(half_ns) / 1e9;

  StepOutputs out;
  std::array<Eigen::Vector3d, kCableCount> f_start;
  Eigen::VectorXd& y = state.flat;

  // Classic RK4 on y = [p; v] with derivative [v; a], in structure-of-arrays layout: the
  // position derivative of a stage is that stage state's velocity. Per element the operations
  // are y + h k for the stages and y + (h/6) (((k1 + 2 k2) + 2 k3) + k4) for the step. Stage 1
  // uses the exchanged joint states as given (tau = 0, no extrapolation arithmetic), so its
  // joint force is bit-identical to hook_force_on_joint().
  double* y0 = y0_.data();
  double* s1 = s1_.data();
  double* s2 = s2_.data();
  double* s3 = s3_.data();
  double* a1 = a1_.data();
  double* a2 = a2_.data();
  double* a3 = a3_.data();
  double* a4 = a4_.data();
  to_soa(y.data(), n, y0);
  to_soa(y.data() + n3, n, y0 + n3);
  const kernels::Kernels& k = kernels::best();
  accelerations_soa(y0, y0 + n3, joints_at_t, wind, t_ns, a1, scratch_, &f_start);
  k.stage(n3, half_s, y0, y0 + n3, a1, s1);
  accelerations_soa(s1, s1 + n3, joints_half, wind, t_ns + half_ns, a2, scratch_, nullptr);
  k.stage(n3, half_s, y0, s1 + n3, a2, s2);
  accelerations_soa(s2, s2 + n3, joints_half, wind, t_ns + half_ns, a3, scratch_, nullptr);
  k.stage(n3, h_s, y0, s2 + n3, a3, s3);
  accelerations_soa(s3, s3 + n3, joints_end, wind, t_ns + dt_ns, a4, scratch_, nullptr);
  double* y1 = y1_.data();
  k.combine(n3, h_s / 6.0, y0, s1 + n3, s2 + n3, s3 + n3, a1, a2, a3, a4, y1);
  to_aos(y1, n, y.data());
  to_aos(y1 + n3, n, y.data() + n3);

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
