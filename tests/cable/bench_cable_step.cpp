// One 1 ms RK4 step of the full chain (2 x 39 masses + payload, Table 1 model), side by side
// with its parts: one derivative evaluation (4 per step), a step with a wind field (one
// window, one shelter box) and the static-equilibrium solve. The context prints the machine.
#include <benchmark/benchmark.h>
#include "bench_machine.hpp"

#include <cstdlib>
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

}  // namespace

int main(int argc, char** argv) {
  tandem::test::add_machine_context();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
