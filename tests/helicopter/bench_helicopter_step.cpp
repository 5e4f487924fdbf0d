// Google Benchmarks of the helicopter core: one 1 ms RK4 model step (without and with the hook
// spring), and the model plus the 500 Hz adaptation stage every other step, as a shell runs it.
// The states come from a recorded closed-loop manoeuvre, so the inflow warm starts and the
// branches are those of real flight. BM_SideBySide times both variants in one loop and prints
// their ratio. The machine (cpu model name, nproc) is printed in the benchmark context.
#include <benchmark/benchmark.h>
#include "bench_machine.hpp"

#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tandem/helicopter/adaptation.hpp"
#include "tandem/helicopter/model.hpp"
#include "tandem/helicopter/trim.hpp"

using namespace tandem::helicopter;

namespace {
const Params& params() {
  static const Params p = load_params(default_params_path());
  return p;
}
const AdaptationGains& gains() {
  static const AdaptationGains g = load_adaptation_gains(default_adaptation_gains_path());
  return g;
}
const Environment kEnv{1.151, 9.7917, Eigen::Vector3d(0, 2.0, 0)};

struct Sample {
  State state;
  ServoInputs u;
};

VelocityCommand command_at(int64_t k) {
  const double t = static_cast<double>(k) * 1e-3;
  VelocityCommand c;
  c.v_world_m_s = Eigen::Vector3d(1.5 * std::sin(0.31 * t), 1.0 * std::sin(0.42 * t), 0.5 * std::sin(0.52 * t));
  c.psi_dot_rad_s = 0.3 * std::sin(0.63 * t);
  return c;
}

const TrimResult& hover() {
  static const TrimResult t = solve_trim(params(), Environment{1.151, 9.7917, Eigen::Vector3d::Zero()});
  return t;
}

/// 5 s of closed-loop manoeuvring, every state and input recorded.
const std::vector<Sample>& recorded() {
  static const std::vector<Sample> rec = [] {
    std::vector<Sample> r;
    AdaptationStage ad(params(), gains(), feedforward_from_trim(hover(), kEnv));
    State s = hover().state;
    ServoInputs u = hover().inputs;
    for (int64_t k = 0; k < 5000; ++k) {
      if (AdaptationStage::runs_on_step(k)) u = ad.update(command_at(k), world_outputs(params(), s));
      r.push_back({s, u});
      s = step(params(), s, u, kEnv, HookInput{}).state;
    }
    return r;
  }();
  return rec;
}

const bool kContext = [] {
  tandem::test::add_machine_context();
  benchmark::AddCustomContext("build", "Release -O3, -ffp-contract=off");
  return true;
}();

void BM_ModelStep(benchmark::State& st) {
  const std::vector<Sample>& rec = recorded();
  std::size_t i = 0;
  for (auto _ : st) {
    const Sample& s = rec[i];
    StepResult r = step(params(), s.state, s.u, kEnv, HookInput{});
    benchmark::DoNotOptimize(r);
    if (++i == rec.size()) i = 0;
  }
  st.counters["sim_s_per_cpu_s"] = benchmark::Counter(static_cast<double>(st.iterations()) * 1e-3, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ModelStep);

void BM_ModelStepWithHook(benchmark::State& st) {
  const std::vector<Sample>& rec = recorded();
  std::size_t i = 0;
  HookInput hook;
  hook.attached = true;
  hook.spring = tandem::physics::SpringDamperParams{10000.0, 0.2, 0.1, false};
  for (auto _ : st) {
    const Sample& s = rec[i];
    hook.node1_world = joint_state_world(params(), s.state);
    hook.node1_world.p_world_m.z() -= 0.101;
    StepResult r = step(params(), s.state, s.u, kEnv, hook);
    benchmark::DoNotOptimize(r);
    if (++i == rec.size()) i = 0;
  }
  st.counters["sim_s_per_cpu_s"] = benchmark::Counter(static_cast<double>(st.iterations()) * 1e-3, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ModelStepWithHook);

/// Closed loop as a shell runs it: each iteration is one 1 ms step, the adaptation on even steps.
void BM_ModelPlusAdaptationEveryOtherStep(benchmark::State& st) {
  AdaptationStage ad(params(), gains(), feedforward_from_trim(hover(), kEnv));
  State s = hover().state;
  ServoInputs u = hover().inputs;
  int64_t k = 0;
  for (auto _ : st) {
    if (AdaptationStage::runs_on_step(k)) u = ad.update(command_at(k), world_outputs(params(), s));
    s = step(params(), s, u, kEnv, HookInput{}).state;
    benchmark::DoNotOptimize(s);
    if (++k == 60000) {  // keep the flight bounded: restart the 60 s manoeuvre
      k = 0;
      s = hover().state;
      ad.reset();
    }
  }
  st.counters["sim_s_per_cpu_s"] = benchmark::Counter(static_cast<double>(st.iterations()) * 1e-3, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ModelPlusAdaptationEveryOtherStep);

/// Both variants over the same recorded samples in one loop, timed block by block; prints
/// microseconds per step of each and their ratio.
void BM_SideBySide(benchmark::State& st) {
  const std::vector<Sample>& rec = recorded();
  AdaptationStage ad(params(), gains(), feedforward_from_trim(hover(), kEnv));
  double t_model = 0, t_both = 0;
  int64_t n = 0;
  using clock = std::chrono::steady_clock;
  for (auto _ : st) {
    const auto t0 = clock::now();
    for (std::size_t i = 0; i < 1000; ++i) {
      StepResult r = step(params(), rec[i].state, rec[i].u, kEnv, HookInput{});
      benchmark::DoNotOptimize(r);
    }
    const auto t1 = clock::now();
    for (std::size_t i = 0; i < 1000; ++i) {
      ServoInputs u = rec[i].u;
      if (AdaptationStage::runs_on_step(static_cast<int64_t>(i))) u = ad.update(command_at(static_cast<int64_t>(i)), world_outputs(params(), rec[i].state));
      StepResult r = step(params(), rec[i].state, u, kEnv, HookInput{});
      benchmark::DoNotOptimize(r);
    }
    const auto t2 = clock::now();
    t_model += std::chrono::duration<double, std::micro>(t1 - t0).count();
    t_both += std::chrono::duration<double, std::micro>(t2 - t1).count();
    n += 1000;
  }
  st.counters["model_us_per_step"] = t_model / static_cast<double>(n);
  st.counters["model_plus_adaptation_us_per_step"] = t_both / static_cast<double>(n);
  st.counters["ratio_with_adaptation"] = t_both / t_model;
}
BENCHMARK(BM_SideBySide)->Unit(benchmark::kMillisecond);
}  // namespace
