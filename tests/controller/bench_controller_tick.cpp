// One FormationController::tick with 0, 2 and 500 obstacles (goal: <= 5 us with 2), for both
// combinations. Prints the machine and, after the run, the ratios measured in this same run.
#include <benchmark/benchmark.h>
#include "bench_machine.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "tandem/controller/formation_controller.hpp"

namespace {

using namespace tandem::controller;

// A mid-flight input: the formation of Section 6 near the static obstacle (active), the
// moving one out of range; the 500 case is a 25 x 20 wall of points 3 m ahead.
ControllerInput make_input(std::vector<ObstacleInput>* obs, int n_obstacles) {
  ControllerInput in;
  in.q << 2.1, 1.0, 8.3, 0.4, -1.9, -0.3, 8.1, 0.35;
  in.q_dot << 0.3, 0.2, 0.05, 0.01, 0.28, 0.22, 0.04, 0.012;
  in.payload_p_world_m = Vector3(0.15, 0.4, 4.7);
  in.payload_v_world_m_s = Vector3(0.31, 0.19, 0.05);
  in.f1_n = 12.3;
  in.f2_n = 11.9;
  const FigureEightReference ref;
  in.reference = ref.sample(55.0);
  const Vector3 xi_c = (in.q.segment<3>(0) + in.q.segment<3>(4) + in.payload_p_world_m) / 3.0;
  obs->clear();
  if (n_obstacles == 2) {
    obs->push_back({xi_c + Vector3(1.5, -2.0, -2.0), Vector3::Zero(), 0.0});     // active
    obs->push_back({Vector3(0.9, 0.0, 11.0), Vector3(0.0, 0.24, 0.0), 0.0});   // out of range
  } else if (n_obstacles == 500) {
    for (int i = 0; i < 25; ++i)
      for (int k = 0; k < 20; ++k)
        obs->push_back({Vector3(xi_c.x() + 3.0, xi_c.y() - 5.0 + 0.4 * i, xi_c.z() - 4.0 + 0.4 * k), Vector3::Zero(), 0.0});
  }
  in.obstacles = *obs;
  return in;
}

void BM_Tick(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  ControllerParams p = ControllerParams::section6();
  p.combination = state.range(1) == 0 ? Combination::kNested : Combination::kStrictAugmented;
  FormationController ctrl(p);
  std::vector<ObstacleInput> obs;
  obs.reserve(500);
  const ControllerInput in = make_input(&obs, n);
  uint32_t active = 0;
  for (auto _ : state) {
    ControllerOutput out = ctrl.tick(in);
    benchmark::DoNotOptimize(out);
    active = out.telemetry.active_obstacles;
  }
  state.counters["active_obstacles"] = active;
  state.SetLabel(std::string(combination_name(p.combination)) + ", " + std::to_string(n) + " obstacles");
}
BENCHMARK(BM_Tick)
    ->ArgsProduct({{0, 2, 500}, {0, 1}})
    ->ArgNames({"obstacles", "strict"})
    ->Unit(benchmark::kMicrosecond);

// Captures each run's real time so that ratios can be printed after the table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    // Plain runs, or the median of repetitions (--benchmark_repetitions=N).
    for (const auto& r : runs) {
      const std::string base = r.run_name.str();
      if (r.run_type == Run::RT_Iteration && !median_seen_.count(base)) {
        real_[base] = r.GetAdjustedRealTime();
        cpu_[base] = r.GetAdjustedCPUTime();
      } else if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        real_[base] = r.GetAdjustedRealTime();
        cpu_[base] = r.GetAdjustedCPUTime();
        median_seen_.insert(base);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void PrintRatios() const {
    for (const auto* table : {&real_, &cpu_}) {
      auto t = [&](const char* name) {
        auto it = table->find(name);
        return it == table->end() ? NAN : it->second;
      };
      const char* what = table == &real_ ? "real" : "cpu";
      const double n0 = t("BM_Tick/obstacles:0/strict:0"), n2 = t("BM_Tick/obstacles:2/strict:0"),
                   n500 = t("BM_Tick/obstacles:500/strict:0"), s2 = t("BM_Tick/obstacles:2/strict:1");
      std::printf("%s time, ratios (same run): tick(2)/tick(0) = %.2f, tick(500)/tick(2) = %.2f, "
                  "strict(2)/nested(2) = %.2f\n",
                  what, n2 / n0, n500 / n2, s2 / n2);
      std::printf("%s time, goal tick(2 obstacles, nested) <= 5 us: %s (%.3f us)\n", what,
                  n2 <= 5.0 ? "met" : "NOT met", n2);
    }
    std::ifstream load("/proc/loadavg");
    std::string l1;
    load >> l1;
    std::printf("load average (1 min) at the end of the run: %s on %u cores; real > cpu time means the\n"
                "benchmark thread waited for a core\n",
                l1.c_str(), std::thread::hardware_concurrency());
  }

 private:
  std::map<std::string, double> real_, cpu_;
  std::set<std::string> median_seen_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  tandem::test::add_machine_context();
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.PrintRatios();
  benchmark::Shutdown();
  return 0;
}
