// One 1 ms RK4 step of the full chain (2 x 39 masses + payload, Table 1 model), side by side
// with its parts: one derivative evaluation (4 per step), a step with a wind field (one
// window, one shelter box) and the static-equilibrium solve. BM_ModelAgainstPlainChain times
// the model's step and a plain RK4 of the same chain (springs, dampers and gravity only: no
// drag, wind, ground, checks or joint outputs; fixed arrays) block by block in one loop and
// prints their ratio: what the model's terms and interfaces cost over the bare integration.
// The context prints the machine.
#include <benchmark/benchmark.h>
#include "bench_machine.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <vector>
#include <fstream>
#include <string>
#include <tandem/cable/cable_initial_states.hpp>
#include <tandem/cable/cable_model.hpp>
#include <tandem/cable/cable_params.hpp>

namespace {

using namespace tandem::cable;

std::string params_path() {
  const char* d = std::getenv("TANDEM_SOURCE_DIR");
  return std::string(d ? d : TANDEM_CABLE_SOURCE_DIR) + "/components/cable/core/params/table1.json";
}

const std::array<Eigen::Vector3d, kCableCount> kJoints = {Eigen::Vector3d(2.0, 0.0, 6.0),
                                                          Eigen::Vector3d(-2.0, 0.0, 6.0)};

// A swinging, waving state (not the equilibrium, so no branch is trivially idle).
CableState moving_state(const CableModel& model) {
  CableState s = hanging_equilibrium(model, kJoints);
  for (int i = 0; i < s.mass_count(); ++i) s.v_world_m_s(i) = Eigen::Vector3d(0.3, 0.2 * (i % 3), -0.1);
  return s;
}

JointStates joints() {
  return {PointState{kJoints[0], Eigen::Vector3d(0.1, 0.0, 0.0)}, PointState{kJoints[1], Eigen::Vector3d(0.1, 0.0, 0.0)}};
}

void BM_CableStep(benchmark::State& st) {
  CableModel model(load_cable_params_file(params_path()));
  CableState s = moving_state(model);
  const WindField calm;
  const JointStates js = joints();
  int64_t t_ns = 0;
  for (auto _ : st) {
    StepOutputs out = model.step(s, js, calm, t_ns, 1'000'000);
    benchmark::DoNotOptimize(out);
    t_ns += 1'000'000;
  }
  st.counters["masses"] = model.mass_count();
  // Simulated seconds per CPU second: the real-time factor of the cable alone.
  st.counters["x_realtime"] = benchmark::Counter(static_cast<double>(st.iterations()) * 1e-3, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CableStep)->Unit(benchmark::kMicrosecond);

void BM_CableStepWithWind(benchmark::State& st) {
  CableModel model(load_cable_params_file(params_path()));
  CableState s = moving_state(model);
  WindField wind;
  wind.windows.push_back({0, int64_t{1} << 62, Eigen::Vector3d(5.5, 0.0, 0.0)});
  wind.shelters.push_back({Eigen::Vector3d(-1.0, -1.0, 0.0), Eigen::Vector3d(1.0, 1.0, 4.0), 0.3});
  const JointStates js = joints();
  int64_t t_ns = 0;
  for (auto _ : st) {
    StepOutputs out = model.step(s, js, wind, t_ns, 1'000'000);
    benchmark::DoNotOptimize(out);
    t_ns += 1'000'000;
  }
}
BENCHMARK(BM_CableStepWithWind)->Unit(benchmark::kMicrosecond);

void BM_CableDerivative(benchmark::State& st) {
  CableModel model(load_cable_params_file(params_path()));
  const CableState s = moving_state(model);
  const WindField calm;
  const JointStates js = joints();
  Eigen::VectorXd a(3 * s.mass_count());
  for (auto _ : st) {
    model.accelerations(s.flat.data(), s.flat.data() + 3 * s.mass_count(), js, calm, 0, a.data());
    benchmark::DoNotOptimize(a.data());
  }
}
BENCHMARK(BM_CableDerivative)->Unit(benchmark::kMicrosecond);

void BM_CableHangingEquilibriumSolve(benchmark::State& st) {
  CableModel model(load_cable_params_file(params_path()));
  for (auto _ : st) {
    CableState s = hanging_equilibrium(model, kJoints);
    benchmark::DoNotOptimize(s.flat.data());
  }
}
BENCHMARK(BM_CableHangingEquilibriumSolve)->Unit(benchmark::kMillisecond);

/// The bare chain: masses 0..2N in CableState order, joint -> node 1 -> ... -> node N -> payload
/// per cable, linear spring-dampers (the model's k, c, L) and gravity. y = [p; v], flat.
class PlainChain {
 public:
  PlainChain(const CableModel& model) : n_per_(model.masses_per_cable()), n_(model.mass_count()) {
    const auto& sp = model.spring();
    k_ = sp.k_n_m;
    c_ = sp.c_n_s_m;
    L_ = sp.rest_length_m;
    g_ = model.params().gravity_m_s2;
    for (int i = 0; i < n_; ++i) inv_m_.push_back(1.0 / model.mass_kg(i));
    for (auto* v : {&k1_, &k2_, &k3_, &k4_, &stage_}) v->assign(6 * n_, 0.0);
  }
  void step(std::vector<double>& y, const JointStates& js, double h) {
    deriv(y.data(), js, 0.0, k1_.data());
    for (int i = 0; i < 6 * n_; ++i) stage_[i] = y[i] + 0.5 * h * k1_[i];
    deriv(stage_.data(), js, 0.5 * h, k2_.data());
    for (int i = 0; i < 6 * n_; ++i) stage_[i] = y[i] + 0.5 * h * k2_[i];
    deriv(stage_.data(), js, 0.5 * h, k3_.data());
    for (int i = 0; i < 6 * n_; ++i) stage_[i] = y[i] + h * k3_[i];
    deriv(stage_.data(), js, h, k4_.data());
    for (int i = 0; i < 6 * n_; ++i) y[i] += h / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
  }

 private:
  // dy = [v; a]; a from the springs between consecutive points, the joint extrapolated by tau.
  void deriv(const double* y, const JointStates& js, double tau, double* dy) const {
    const double* p = y;
    const double* v = y + 3 * n_;
    double* a = dy + 3 * n_;
    for (int i = 0; i < 3 * n_; ++i) dy[i] = v[i];
    for (int i = 0; i < 3 * n_; ++i) a[i] = 0.0;
    auto spring = [&](const double* pa, const double* va, const double* pb, const double* vb, double* f) {
      const double s[3] = {pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]};
      const double r = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
      const double kr = k_ * (r - L_) / r;
      for (int d = 0; d < 3; ++d) f[d] = -c_ * (va[d] - vb[d]) - kr * s[d];
    };
    const int payload = 2 * n_per_;
    for (int c = 0; c < kCableCount; ++c) {
      const int first = c * n_per_;
      double pj[3], vj[3], f[3];
      for (int d = 0; d < 3; ++d) {
        vj[d] = js[c].v_world_m_s[d];
        pj[d] = js[c].p_world_m[d] + tau * vj[d];
      }
      spring(pj, vj, p + 3 * first, v + 3 * first, f);
      for (int d = 0; d < 3; ++d) a[3 * first + d] -= f[d];
      for (int j = 0; j < n_per_; ++j) {
        const int ia = first + j, ib = j + 1 < n_per_ ? ia + 1 : payload;
        spring(p + 3 * ia, v + 3 * ia, p + 3 * ib, v + 3 * ib, f);
        for (int d = 0; d < 3; ++d) {
          a[3 * ia + d] += f[d];
          a[3 * ib + d] -= f[d];
        }
      }
    }
    for (int i = 0; i < n_; ++i) {
      for (int d = 0; d < 3; ++d) a[3 * i + d] *= inv_m_[i];
      a[3 * i + 2] -= g_;
    }
  }
  int n_per_, n_;
  double k_ = 0, c_ = 0, L_ = 0, g_ = 0;
  std::vector<double> inv_m_, k1_, k2_, k3_, k4_, stage_;
};

void BM_ModelAgainstPlainChain(benchmark::State& st) {
  CableModel model(load_cable_params_file(params_path()));
  CableState s = moving_state(model);
  std::vector<double> y(s.flat.data(), s.flat.data() + s.flat.size());
  PlainChain plain(model);
  WindField wind;  // the figure-eight's: one window, no shelter
  wind.windows.push_back({0, int64_t{1} << 62, Eigen::Vector3d(5.5, 0.0, 0.0)});
  const JointStates js = joints();
  using clock = std::chrono::steady_clock;
  double t_model_s = 0, t_plain_s = 0;
  int64_t steps = 0, t_ns = 0;
  for (auto _ : st) {
    const auto t0 = clock::now();
    for (int i = 0; i < 200; ++i, t_ns += 1'000'000) benchmark::DoNotOptimize(model.step(s, js, wind, t_ns, 1'000'000));
    const auto t1 = clock::now();
    for (int i = 0; i < 200; ++i) plain.step(y, js, 1e-3);
    benchmark::DoNotOptimize(y.data());
    const auto t2 = clock::now();
    t_model_s += std::chrono::duration<double>(t1 - t0).count();
    t_plain_s += std::chrono::duration<double>(t2 - t1).count();
    steps += 200;
  }
  st.counters["model_us_per_step"] = 1e6 * t_model_s / static_cast<double>(steps);
  st.counters["plain_us_per_step"] = 1e6 * t_plain_s / static_cast<double>(steps);
  st.counters["ratio_model_to_plain"] = t_model_s / t_plain_s;
}
BENCHMARK(BM_ModelAgainstPlainChain)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  tandem::test::add_machine_context();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
