// The vectorised cable model computes what the force laws say, bit for bit:
//  - model.accelerations() equals the laws evaluated mass by mass with the shared Eigen
//    expressions (tandem::physics::spring_damper_force_on_a, hook_force_on_joint) in the
//    order the model states, over states that touch every branch: slack and taut springs
//    (tension-only too), coincident masses (r = 0), masses below the ground moving up and
//    down, wind with and without a shelter;
//  - the baseline and the AVX2 builds of the per-element loops give the same bits on every
//    element count from 0 to 100 (every remainder of the vector loops).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "cable_kernels.hpp"
#include "cable_test_support.hpp"

namespace tandem::cable::test {
namespace {

using physics::hook_force_on_joint;
using physics::spring_damper_force_on_a;

// The derivative mass by mass, as the laws read (the model's documented order).
std::vector<double> reference_accelerations(const CableModel& model, const CableState& s, const JointStates& joints,
                                            const WindField& wind, int64_t t_ns) {
  const CableParams& prm = model.params();
  const DerivedConstants& d = model.derived();
  const int n_per = prm.masses_per_cable, n = s.mass_count(), payload = s.payload_index();
  std::vector<double> acc(3 * n, 0.0);
  auto a = [&](int i) { return Eigen::Map<Eigen::Vector3d>(acc.data() + 3 * i); };
  for (int c = 0; c < kCableCount; ++c) {
    const int first = c * n_per;
    a(first) -= hook_force_on_joint(model.spring(), joints[c], s.point(first));
    for (int j = 0; j < n_per; ++j) {
      const int ia = first + j, ib = j + 1 < n_per ? ia + 1 : payload;
      const Eigen::Vector3d f =
          spring_damper_force_on_a(model.spring(), s.p_world_m(ia), s.v_world_m_s(ia), s.p_world_m(ib), s.v_world_m_s(ib));
      a(ia) += f;
      a(ib) -= f;
    }
  }
  const Eigen::Vector3d w = wind.uniform_at(t_ns);
  for (int i = 0; i < n; ++i) {
    const bool pl = i == payload;
    const double m = model.mass_kg(i);
    const Eigen::Vector3d p = s.p_world_m(i), v = s.v_world_m_s(i);
    auto f = a(i);
    f.z() -= m * prm.gravity_m_s2;
    const Eigen::Vector3d v_rel = wind.shelters.empty() ? Eigen::Vector3d(v - w) : Eigen::Vector3d(v - wind.shelter_factor(p) * w);
    f -= (pl ? d.payload_air_friction_n_s_m : prm.air_friction_n_s_m) * v_rel;
    f -= ((pl ? d.payload_drag_factor_kg_m : d.link_drag_factor_kg_m) * v_rel.norm()) * v_rel;
    const double depth_m = prm.ground_height_m - p.z();
    if (depth_m > 0.0) {
      f.z() += (pl ? d.payload_ground_repulsion_n_m : prm.ground_repulsion_n_m) * depth_m;
      const double c_gf = pl ? d.payload_ground_friction_n_s_m : prm.ground_friction_n_s_m;
      f.x() -= c_gf * v.x();
      f.y() -= c_gf * v.y();
      if (v.z() < 0.0) f.z() -= (pl ? d.payload_ground_absorption_n_s_m : prm.ground_absorption_n_s_m) * v.z();
    }
    f /= m;
  }
  return acc;
}

// A jumbled chain near the ground: random offsets around a hanging line, some masses on top
// of their neighbour (r = 0), some below the ground, velocities of both signs.
CableState jumbled(const CableModel& model, std::mt19937_64& rng) {
  CableState s = CableState::zeros(model.masses_per_cable());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < s.mass_count(); ++i) {
    s.p_world_m(i) = Eigen::Vector3d(0.08 * i + 0.05 * u(rng), 0.05 * u(rng), 0.3 * u(rng));
    s.v_world_m_s(i) = Eigen::Vector3d(u(rng), u(rng), u(rng));
    if (i % 11 == 5) s.set_point(i, s.point(i - 1));  // coincident with its neighbour
  }
  return s;
}

void expect_bits_equal(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    uint64_t x, y;
    std::memcpy(&x, &a[i], 8);
    std::memcpy(&y, &b[i], 8);
    ASSERT_EQ(x, y) << what << ": element " << i << " " << a[i] << " vs " << b[i];
  }
}

TEST(CableKernels, AccelerationsEqualTheLawsMassByMass) {
  std::mt19937_64 rng(20261222);
  for (const bool tension_only : {false, true}) {
    CableParams prm = table1();
    prm.spring_tension_only = tension_only;
    const CableModel model(prm);
    WindField windy, sheltered;
    windy.windows.push_back({0, 1'000'000'000, Eigen::Vector3d(5.5, -1.0, 0.3)});
    sheltered = windy;
    sheltered.shelters.push_back({Eigen::Vector3d(0.5, -1.0, -1.0), Eigen::Vector3d(2.5, 1.0, 1.0), 0.3});
    for (const WindField* wind : {&windy, &sheltered}) {
      for (int trial = 0; trial < 20; ++trial) {
        const CableState s = jumbled(model, rng);
        const JointStates joints = {PointState{Eigen::Vector3d(-0.1, 0.0, 0.2), Eigen::Vector3d(0.1, 0.0, -0.3)},
                                    PointState{s.p_world_m(0), s.v_world_m_s(0)}};  // r = 0 on a hook spring
        std::vector<double> got(3 * s.mass_count());
        model.accelerations(s.flat.data(), s.flat.data() + 3 * s.mass_count(), joints, *wind, 0, got.data());
        expect_bits_equal(got, reference_accelerations(model, s, joints, *wind, 0),
                          std::string(tension_only ? "tension-only" : "linear") + (wind->shelters.empty() ? "" : ", sheltered"));
      }
    }
  }
}

TEST(CableKernels, BaselineAndAvx2BuildsGiveTheSameBits) {
  const kernels::Kernels* avx2 = kernels::avx2_build();
  if (!avx2) GTEST_SKIP() << "no AVX2 build or this CPU has no AVX2";
  const kernels::Kernels& base = kernels::baseline_build();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n <= 100; ++n) {
    const int m = n + 1;  // chain_springs reads point count + 1
    std::vector<double> p(3 * m), v(3 * m), consts(7 * m), shelter(m);
    for (double& x : p) x = 0.2 * u(rng);
    for (double& x : v) x = u(rng);
    for (int i = 0; i + 1 < m; i += 7) std::copy_n(&p[i], 1, &p[i + 1]);  // some r = 0 in x
    for (double& x : consts) x = 1.0 + u(rng);
    for (double& x : shelter) x = 0.5 + 0.5 * u(rng);
    for (const bool tension_only : {false, true}) {
      const kernels::SpringLaw law{-0.2, 10000.0, 0.1, tension_only};
      std::vector<double> f1(3 * m, 0.0), f2(3 * m, 0.0);
      base.chain_springs(law, n, &p[0], &p[m], &p[2 * m], &v[0], &v[m], &v[2 * m], &f1[0], &f1[m], &f1[2 * m]);
      avx2->chain_springs(law, n, &p[0], &p[m], &p[2 * m], &v[0], &v[m], &v[2 * m], &f2[0], &f2[m], &f2[2 * m]);
      expect_bits_equal(f1, f2, "chain_springs n=" + std::to_string(n));
    }
    const kernels::MassTerms t{&consts[0],     &consts[m],     &consts[2 * m], &consts[3 * m], &consts[4 * m],
                               &consts[5 * m], &consts[6 * m], 0.0,            {1.5, -0.5, 0.25}};
    for (const double* sh : {static_cast<const double*>(nullptr), static_cast<const double*>(shelter.data())}) {
      std::vector<double> a1(3 * m), a2;
      for (double& x : a1) x = u(rng);
      a2 = a1;
      base.mass_terms(t, m, sh, &p[2 * m], &v[0], &v[m], &v[2 * m], &a1[0], &a1[m], &a1[2 * m]);
      avx2->mass_terms(t, m, sh, &p[2 * m], &v[0], &v[m], &v[2 * m], &a2[0], &a2[m], &a2[2 * m]);
      expect_bits_equal(a1, a2, "mass_terms n=" + std::to_string(m));
    }
    // y = [p; v] of m masses and eight derivative arrays from the same random numbers.
    const int n3 = 3 * m;
    std::vector<double> y(2 * n3), k(8 * n3), s1(2 * n3), s2(2 * n3), o1(2 * n3), o2(2 * n3);
    for (double& x : y) x = u(rng);
    for (double& x : k) x = u(rng);
    base.stage(n3, 5e-4, y.data(), &k[0], &k[n3], s1.data());
    avx2->stage(n3, 5e-4, y.data(), &k[0], &k[n3], s2.data());
    expect_bits_equal(s1, s2, "stage n=" + std::to_string(m));
    base.combine(n3, 1e-3 / 6.0, y.data(), &k[0], &k[n3], &k[2 * n3], &k[3 * n3], &k[4 * n3], &k[5 * n3], &k[6 * n3],
                 o1.data());
    avx2->combine(n3, 1e-3 / 6.0, y.data(), &k[0], &k[n3], &k[2 * n3], &k[3 * n3], &k[4 * n3], &k[5 * n3], &k[6 * n3],
                  o2.data());
    expect_bits_equal(o1, o2, "combine n=" + std::to_string(m));
  }
}

}  // namespace
}  // namespace tandem::cable::test
