#include "tandem/cable/cable_initial_states.hpp"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace tandem::cable {
namespace {

using Vec3 = Eigen::Vector3d;
using Joints3 = std::array<Vec3, kCableCount>;

JointStates at_rest(const Joints3& joints) {
  JointStates js;
  for (int c = 0; c < kCableCount; ++c) js[c] = PointState{joints[c], Vec3::Zero()};
  return js;
}

double max_free_residual(const Eigen::VectorXd& f, int payload, bool payload_pinned) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    if (payload_pinned && i / 3 == payload) continue;
    m = std::max(m, std::abs(f[i]));
  }
  return m;
}

// Potential energy of a configuration at rest, minus the work of the held wind forces:
// the merit function whose gradient is minus the static force.
double merit(const CableModel& model, const CableState& s, const JointStates& js, const Eigen::VectorXd& f_wind) {
  double e = model.mechanical_energy_j(s, js);
  if (f_wind.size() > 0) e -= f_wind.dot(s.flat.head(f_wind.size()));
  return e;
}

void add_block(std::vector<Eigen::Triplet<double>>& t, int row_mass, int col_mass, const Eigen::Matrix3d& b) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (b(r, c) != 0.0) t.emplace_back(3 * row_mass + r, 3 * col_mass + c, b(r, c));
}

// Stiffness (Hessian of the potential) of one spring, with the geometric term clamped at zero
// for compressed springs so the matrix stays positive semi-definite.
Eigen::Matrix3d spring_block(const tandem::physics::SpringDamperParams& sp, const Vec3& pa, const Vec3& pb) {
  const Vec3 s = pa - pb;
  const double r = s.norm();
  if (r <= 0.0 || (sp.tension_only && r < sp.rest_length_m)) return Eigen::Matrix3d::Zero();
  const Vec3 u = s / r;
  const Eigen::Matrix3d uu = u * u.transpose();
  const double geo = std::max(0.0, 1.0 - sp.rest_length_m / r);
  return sp.k_n_m * (uu + geo * (Eigen::Matrix3d::Identity() - uu));
}

Eigen::SparseMatrix<double> stiffness(const CableModel& model, const CableState& s, const Joints3& joints) {
  const CableParams& prm = model.params();
  const int n_per = prm.masses_per_cable;
  const int payload = s.payload_index();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(9 * 4 * (2 * n_per + 2) + 3 * s.mass_count()));
  for (int c = 0; c < kCableCount; ++c) {
    const int first = s.node_index(c, 1);
    add_block(t, first, first, spring_block(model.spring(), joints[c], s.p_world_m(first)));
    for (int j = 0; j < n_per; ++j) {
      const int ia = first + j;
      const int ib = (j + 1 < n_per) ? ia + 1 : payload;
      const Eigen::Matrix3d k = spring_block(model.spring(), s.p_world_m(ia), s.p_world_m(ib));
      add_block(t, ia, ia, k);
      add_block(t, ib, ib, k);
      add_block(t, ia, ib, -k);
      add_block(t, ib, ia, -k);
    }
  }
  for (int i = 0; i < s.mass_count(); ++i) {
    if (s.p_world_m(i).z() < prm.ground_height_m) {
      const double k_g = (i == payload) ? model.derived().payload_ground_repulsion_n_m : prm.ground_repulsion_n_m;
      t.emplace_back(3 * i + 2, 3 * i + 2, k_g);
    }
  }
  const int n = 3 * s.mass_count();
  Eigen::SparseMatrix<double> h(n, n);
  h.setFromTriplets(t.begin(), t.end());
  return h;
}

// Points along a polyline (vertices `path`; the last segment extends without limit), each at
// chord distance `spacing` from the previous one, starting from path[0]. seg_out/t_out give
// each point's segment and parameter along it.
std::vector<Vec3> chord_walk(const std::vector<Vec3>& path, double spacing, int count, std::vector<int>* seg_out,
                             std::vector<double>* t_out) {
  std::vector<Vec3> pts;
  pts.reserve(count);
  Vec3 cur = path[0];
  int seg = 0;
  double t_cur = 0.0;
  const int last = static_cast<int>(path.size()) - 2;
  for (int k = 0; k < count; ++k) {
    bool found = false;
    for (int s = seg; s <= last && !found; ++s) {
      const Vec3 a = path[s];
      const Vec3 d = path[s + 1] - a;
      const double dd = d.squaredNorm();
      if (dd == 0.0) continue;
      const Vec3 ac = a - cur;
      // |a + t d - cur|^2 = spacing^2, forward (larger) root.
      const double b = d.dot(ac);
      const double cq = ac.squaredNorm() - spacing * spacing;
      const double disc = b * b - dd * cq;
      if (disc < 0.0) continue;
      const double t = (-b + std::sqrt(disc)) / dd;
      const double t_min = (s == seg) ? t_cur : 0.0;
      if (t >= t_min && (t <= 1.0 || s == last)) {
        cur = a + t * d;
        seg = s;
        t_cur = t;
        found = true;
      }
    }
    if (!found) throw std::logic_error("chord_walk: no forward point");
    pts.push_back(cur);
    if (seg_out) seg_out->push_back(seg);
    if (t_out) t_out->push_back(t_cur);
  }
  return pts;
}

// Initial guess for a hanging chain from joint j to point p with n nodes: a straight line if
// the chord is at least the cable length, otherwise a V sagging below the chord with the
// cable's length, nodes equally spaced along it.
void lay_hanging_guess(CableState& s, int cable, const Vec3& j, const Vec3& p, double rest_m) {
  const int n = s.masses_per_cable;
  const double len = (n + 1) * rest_m * (1.0 + 1e-4);  // slightly stretched: springs in tension
  const double chord = (p - j).norm();
  std::vector<Vec3> path;
  if (chord >= len) {
    path = {j, p};
  } else {
    const Vec3 mid = 0.5 * (j + p);
    const double sag = 0.5 * std::sqrt(len * len - chord * chord);
    // Sag "down" perpendicular to the chord, in the vertical plane through it where defined.
    Vec3 down = -Vec3::UnitZ();
    const Vec3 u = chord > 0.0 ? Vec3((p - j) / chord) : Vec3::UnitX();
    down -= down.dot(u) * u;
    if (down.norm() < 1e-9) down = Vec3::UnitX() - Vec3::UnitX().dot(u) * u;
    down.normalize();
    path = {j, mid + sag * down, p};
  }
  // Equal arc-length spacing along the path.
  std::vector<double> acc = {0.0};
  for (std::size_t i = 1; i < path.size(); ++i) acc.push_back(acc.back() + (path[i] - path[i - 1]).norm());
  const double total = acc.back();
  for (int k = 1; k <= n; ++k) {
    const double target = total * k / (n + 1);
    std::size_t seg = 1;
    while (seg + 1 < path.size() && acc[seg] < target) ++seg;
    const double seg_len = acc[seg] - acc[seg - 1];
    const double t = seg_len > 0.0 ? (target - acc[seg - 1]) / seg_len : 0.0;
    s.p_world_m(s.node_index(cable, k)) = path[seg - 1] + t * (path[seg] - path[seg - 1]);
  }
}

}  // namespace

Eigen::VectorXd static_forces(const CableModel& model, const CableState& state, const Joints3& joints_world_m,
                              const WindField* wind, int64_t wind_t_ns) {
  CableState rest = state;
  rest.flat.tail(3 * state.mass_count()).setZero();
  const WindField calm;
  Eigen::VectorXd a(3 * state.mass_count());
  model.accelerations(rest.flat.data(), rest.flat.data() + 3 * state.mass_count(), at_rest(joints_world_m),
                      wind ? *wind : calm, wind_t_ns, a.data());
  for (int i = 0; i < state.mass_count(); ++i) a.segment<3>(3 * i) *= model.mass_kg(i);
  return a;
}

namespace {

/// Zeroes the payload's rows and columns of a stiffness matrix: a pinned payload does not move.
void freeze_payload(Eigen::SparseMatrix<double>& h, int payload) {
  for (int k_outer = 0; k_outer < h.outerSize(); ++k_outer)
    for (Eigen::SparseMatrix<double>::InnerIterator e(h, k_outer); e; ++e)
      if (e.row() / 3 == payload || e.col() / 3 == payload) e.valueRef() = 0.0;
}

[[noreturn]] void fail_to_converge(double res, int it, const EquilibriumOptions& opt) {
  std::ostringstream os;
  os << "static equilibrium did not converge: largest net force " << res << " N after " << it
     << " iterations (tolerance " << opt.force_tolerance_n << " N)";
  throw std::runtime_error(os.str());
}

}  // namespace

CableState solve_static(const CableModel& model, CableState s, const Joints3& joints_world_m,
                        const EquilibriumOptions& opt, EquilibriumReport* report) {
  if (s.masses_per_cable != model.masses_per_cable()) {
    throw std::invalid_argument("solve_static: guess has the wrong number of masses per cable");
  }
  for (int c = 0; c < kCableCount; ++c) {
    if (!joints_world_m[c].allFinite())
      throw std::invalid_argument("solve_static: joint " + std::to_string(c) + " position is not finite");
  }
  const int n_mass = s.mass_count();
  const int n3 = 3 * n_mass;
  const int payload = s.payload_index();
  const bool pinned = opt.pinned_payload_world_m.has_value();
  s.flat.tail(n3).setZero();
  if (pinned) s.p_world_m(payload) = *opt.pinned_payload_world_m;
  const JointStates js = at_rest(joints_world_m);
  const WindField calm;
  const WindField& wind = opt.wind ? *opt.wind : calm;

  auto wind_forces = [&](const CableState& st) {
    // The static wind force at rest: static_forces with wind minus without.
    if (!opt.wind) return Eigen::VectorXd();
    return Eigen::VectorXd(static_forces(model, st, joints_world_m, &wind, opt.wind_t_ns) -
                           static_forces(model, st, joints_world_m, nullptr, 0));
  };
  auto free_forces = [&](const CableState& st) {
    Eigen::VectorXd f = static_forces(model, st, joints_world_m, opt.wind ? &wind : nullptr, opt.wind_t_ns);
    if (pinned) f.segment<3>(3 * payload).setZero();
    return f;
  };

  const double k = model.params().spring_rate_n_m;
  double mu = 1e-6 * k;
  const double mu_min = 1e-12 * k;
  Eigen::VectorXd f = free_forces(s);
  double res = max_free_residual(f, payload, pinned);
  int it = 0;
  for (; it < opt.max_iterations && !(res < opt.force_tolerance_n); ++it) {
    const Eigen::VectorXd f_wind = wind_forces(s);
    const double phi0 = merit(model, s, js, f_wind);
    Eigen::SparseMatrix<double> h = stiffness(model, s, joints_world_m);
    if (pinned) freeze_payload(h, payload);
    bool accepted = false;
    for (int tries = 0; tries < 40 && !accepted; ++tries) {
      Eigen::SparseMatrix<double> a = h;
      for (int i = 0; i < n3; ++i) a.coeffRef(i, i) += (pinned && i / 3 == payload) ? 1.0 : mu;
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(a);
      if (ldlt.info() != Eigen::Success) {
        mu *= 10.0;
        continue;
      }
      const Eigen::VectorXd delta = ldlt.solve(f);
      CableState trial = s;
      trial.flat.head(n3) += delta;
      const Eigen::VectorXd f_trial = free_forces(trial);
      const double res_trial = max_free_residual(f_trial, payload, pinned);
      const double phi_trial = merit(model, trial, js, f_wind);
      if (trial.flat.allFinite() && std::isfinite(res_trial) && (phi_trial < phi0 || res_trial < res)) {
        s = std::move(trial);
        f = f_trial;
        res = res_trial;
        mu = std::max(mu * 0.3, mu_min);
        accepted = true;
      } else {
        mu *= 10.0;
      }
    }
    if (!accepted) break;
  }
  if (report) {
    report->iterations = it;
    report->max_residual_n = res;
  }
  if (!(res < opt.force_tolerance_n)) fail_to_converge(res, it, opt);
  return s;
}

CableState hanging_equilibrium(const CableModel& model, const Joints3& joints_world_m, const EquilibriumOptions& opt,
                               EquilibriumReport* report) {
  const CableParams& prm = model.params();
  CableState s = CableState::zeros(prm.masses_per_cable);
  const double len = model.derived().cable_length_m;
  Vec3 p;
  if (opt.pinned_payload_world_m) {
    p = *opt.pinned_payload_world_m;
  } else {
    // Below the joints' midpoint, as low as the shorter reach allows.
    const Vec3 mid = 0.5 * (joints_world_m[0] + joints_world_m[1]);
    p = mid;
    double z = mid.z();
    for (int c = 0; c < kCableCount; ++c) {
      const double dh = (joints_world_m[c] - mid).head<2>().norm();
      const double drop = std::sqrt(std::max(len * len - dh * dh, 0.01 * len * len));
      z = std::min(z, joints_world_m[c].z() - drop);
    }
    p.z() = z;
  }
  s.p_world_m(s.payload_index()) = p;
  for (int c = 0; c < kCableCount; ++c) lay_hanging_guess(s, c, joints_world_m[c], p, prm.spring_rest_length_m);
  return solve_static(model, s, joints_world_m, opt, report);
}

CableState resting_on_ground(const CableModel& model, const Joints3& joints_world_m, const Eigen::Vector2d& payload_xy,
                             EquilibriumReport* report) {
  const CableParams& prm = model.params();
  const DerivedConstants& d = model.derived();
  if (!(prm.ground_repulsion_n_m > 0.0)) {
    throw std::invalid_argument("resting_on_ground: ground_repulsion_n_m is 0, nothing can rest on the ground");
  }
  const int n = prm.masses_per_cable;
  const double rest = prm.spring_rest_length_m;
  // Ground equilibrium depths m g / k_g (equal for links and payload when the payload's k_g is
  // scaled by the mass ratio, but each computed from its own constants).
  const double z_link = prm.ground_height_m - prm.link_mass_kg * prm.gravity_m_s2 / prm.ground_repulsion_n_m;
  const double z_payload =
      prm.ground_height_m - prm.payload_mass_kg * prm.gravity_m_s2 / d.payload_ground_repulsion_n_m;
  const Vec3 p(payload_xy.x(), payload_xy.y(), z_payload);

  CableState s = CableState::zeros(n);
  s.p_world_m(s.payload_index()) = p;
  for (int c = 0; c < kCableCount; ++c) {
    const Vec3 j = joints_world_m[c];
    if (!j.allFinite()) throw std::invalid_argument("resting_on_ground: joint " + std::to_string(c) + " not finite");
    const Vec3 g(j.x(), j.y(), std::min(j.z(), z_link));
    const Vec3 pg(p.x(), p.y(), z_link);
    Eigen::Vector2d along = (pg - g).head<2>();
    const double base = along.norm();
    along = base > 0.0 ? Eigen::Vector2d(along / base) : Eigen::Vector2d(1.0, 0.0);
    const Vec3 left(-along.y(), along.x(), 0.0);
    const double drop = j.z() - g.z();
    if (drop + base + rest > d.cable_length_m) {
      throw std::invalid_argument("resting_on_ground: cable " + std::to_string(c) + " (" +
                                  std::to_string(d.cable_length_m) + " m) is too short to lie slack from joint " +
                                  "height " + std::to_string(drop) + " m over " + std::to_string(base) + " m");
    }
    // Path joint -> ground below it -> apex D (offset `h` to the left) -> payload, the last
    // segment extended. Signed distance of node N before the payload, as a function of h;
    // bisect for it to equal one rest length (node N -> payload link at rest length).
    auto lay = [&](double h, std::vector<Vec3>* nodes) {
      const Vec3 apex = 0.5 * (g + pg) + h * left;
      const std::vector<Vec3> path = {j, g, apex, pg};
      std::vector<int> seg;
      std::vector<double> t;
      std::vector<Vec3> pts = chord_walk(path, rest, n, &seg, &t);
      const double dist = (pts.back() - p).norm();
      const bool before = seg.back() < 2 || t.back() < 1.0;
      if (nodes) *nodes = std::move(pts);
      return before ? dist : -dist;
    };
    double lo = 0.0, hi = d.cable_length_m;
    if (lay(hi, nullptr) < rest) throw std::logic_error("resting_on_ground: bracket failed");
    for (int it = 0; it < 200 && hi - lo > 1e-15 * d.cable_length_m; ++it) {
      const double mid = 0.5 * (lo + hi);
      (lay(mid, nullptr) < rest ? lo : hi) = mid;
    }
    std::vector<Vec3> nodes;
    lay(hi, &nodes);
    for (int k = 1; k <= n; ++k) s.p_world_m(s.node_index(c, k)) = nodes[k - 1];
  }
  EquilibriumOptions opt;
  return solve_static(model, s, joints_world_m, opt, report);
}

}  // namespace tandem::cable
