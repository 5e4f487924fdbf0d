// Latency of the control path on loopback (a benchmark, not a test): a vehicle state
// written -> the velocity command computed from it written, p50 and p99, for each vendor and
// mixed. Goal: p99 <= 1 ms.
//
// Two processes: this one writes tandem/vehicle_state (async::State QoS) on vendor A and takes
// tandem/velocity_command (async::Command) back; a forked child on vendor B takes each state,
// runs one FormationController::tick (the Section 6 controller with two obstacles) and writes
// the command, stamping it with its CLOCK_MONOTONIC write time (one clock on one machine).
// latency = command write time - state write time: two DDS hops would double-count, so the
// return trip is not in the figure. The child waits on the transport's notifier, as the
// executors do; an async run's executor adds up to one 1 ms iteration of polling on top.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <thread>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_machine.hpp"
#include "tandem/controller/formation_controller.hpp"
#include "tandem/controller/reference_trajectory.hpp"
#include "tandem/msg/messages.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

namespace tr = tandem::transport;
namespace msg = tandem::msg;
namespace ctl = tandem::controller;

namespace {

constexpr const char* kControllerSide = "--controller-side";  // argv[1] of the child

int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

tr::QosProfile qos(const std::string& topic) {
  return tr::default_topic_table().qos(topic, tr::RunMode::Async, tr::default_qos_profiles());
}

/// The controller side: state in, one tick, command out, until killed.
[[noreturn]] void controller_side(tr::Vendor vendor, uint32_t domain) {
  auto p = tr::make_participant({vendor, domain, "bench-controller"});
  auto states = p->create_reader<msg::VehicleState>("tandem/vehicle_state", qos("tandem/vehicle_state"));
  auto commands = p->create_writer<msg::VelocityCommand>("tandem/velocity_command", qos("tandem/velocity_command"));
  ctl::FormationController controller(ctl::ControllerParams::section6());
  const ctl::FigureEightReference ref;
  std::vector<ctl::ObstacleInput> obstacles = {{ctl::Vector3(7.0, 2.0, 6.0), ctl::Vector3::Zero(), 0.0},
                                               {ctl::Vector3(0.9, 0.0, 11.0), ctl::Vector3(0.0, 0.24, 0.0), 0.0}};
  for (;;) {
    const uint64_t gen = p->notifier().generation();
    states.take_each([&](const msg::VehicleState& s) {
      ctl::ControllerInput in;
      in.q << s.p_world_m[0], s.p_world_m[1], s.p_world_m[2], s.psi_rad, s.p_world_m[0] - 2.0, s.p_world_m[1], s.p_world_m[2], 0.0;
      in.q_dot.setZero();
      in.payload_p_world_m = ctl::Vector3(s.p_world_m[0] - 1.0, s.p_world_m[1], s.p_world_m[2] - 3.5);
      in.payload_v_world_m_s.setZero();
      in.f1_n = 9.8;
      in.f2_n = 9.8;
      in.reference = ref.sample(30.0);
      in.obstacles = obstacles;
      const ctl::ControllerOutput out = controller.tick(in);
      msg::VelocityCommand c;
      c.vehicle_id = 1;
      c.v_world_m_s = {out.v_c[0], out.v_c[1], out.v_c[2]};
      c.psi_dot_rad_s = out.v_c[3];
      c.header.step = s.header.step;  // which state this command answers
      c.header.stamp_ns = mono_ns();  // when it was written
      commands.write(c);
    });
    p->notifier().wait_for(gen, std::chrono::milliseconds(50));
  }
}

void BM_StateToCommand(benchmark::State& state, tr::Vendor state_vendor, tr::Vendor controller_vendor) {
  const uint32_t domain = tandem::test::test_domain();
  // A fresh process, not a bare fork: after an earlier pair, this process holds a vendor's
  // singletons whose threads a forked child would not have (a forked Fast DDS controller side
  // then received nothing: 2000 of 2000 lost).
  const pid_t child = fork();
  if (child == 0) {
    const std::string vendor = tr::to_string(controller_vendor), dom = std::to_string(domain);
    execl("/proc/self/exe", "bench_state_to_command", kControllerSide, vendor.c_str(), dom.c_str(), nullptr);
    _exit(127);
  }
  auto p = tr::make_participant({state_vendor, domain, "bench-vehicle"});
  auto states = p->create_writer<msg::VehicleState>("tandem/vehicle_state", qos("tandem/vehicle_state"));
  auto commands = p->create_reader<msg::VelocityCommand>("tandem/velocity_command", qos("tandem/velocity_command"));
  uint64_t seq = 0;
  // Returns the latency of one exchange [ns], or -1 when no answer came within the timeout.
  auto exchange = [&](std::chrono::milliseconds timeout) -> int64_t {
    msg::VehicleState s;
    s.vehicle_id = 1;
    s.p_world_m = {7.0, 2.0, 4.0};
    s.header.step = ++seq;
    const int64_t t0 = mono_ns();
    s.header.stamp_ns = t0;
    states.write(s);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int64_t latency = -1;
    while (latency < 0 && std::chrono::steady_clock::now() < deadline) {
      const uint64_t gen = p->notifier().generation();
      commands.take_each([&](const msg::VelocityCommand& c) {
        if (c.header.step == seq) latency = c.header.stamp_ns - t0;
      });
      if (latency < 0) p->notifier().wait_for(gen, std::chrono::milliseconds(5));
    }
    return latency;
  };
  // Discovery, and the Cyclone volatile start-up loss: exchange until answers come back.
  int warm = 0;
  for (int i = 0; i < 2000 && warm < 50; ++i) warm += exchange(std::chrono::milliseconds(20)) >= 0 ? 1 : 0;
  std::vector<double> us;
  int64_t lost = 0;
  for (auto _ : state) {
    const int64_t ns = exchange(std::chrono::milliseconds(200));
    if (ns < 0) {
      ++lost;
      state.SetIterationTime(0.2);
      continue;
    }
    us.push_back(static_cast<double>(ns) * 1e-3);
    state.SetIterationTime(static_cast<double>(ns) * 1e-9);
    // 1 kHz, as the state streams: the figure is per sample, not under back-to-back load.
    std::this_thread::sleep_for(std::chrono::microseconds(1000));
  }
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  std::sort(us.begin(), us.end());
  auto pct = [&](double q) { return us.empty() ? 0.0 : us[std::min(us.size() - 1, static_cast<std::size_t>(q * us.size()))]; };
  state.counters["p50_us"] = pct(0.50);
  state.counters["p99_us"] = pct(0.99);
  state.counters["max_us"] = us.empty() ? 0.0 : us.back();
  state.counters["lost"] = static_cast<double>(lost);
  std::printf("%s -> %s: p50 %.1f us, p99 %.1f us, max %.1f us, %zu samples, %lld lost\n", tr::to_string(state_vendor),
              tr::to_string(controller_vendor), pct(0.5), pct(0.99), us.empty() ? 0.0 : us.back(), us.size(),
              static_cast<long long>(lost));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == kControllerSide) {
    const auto vendor = tr::parse_vendor(argv[2]);
    if (!vendor) {
      std::fprintf(stderr, "bench_state_to_command: unknown vendor '%s'\n", argv[2]);
      return 2;
    }
    controller_side(*vendor, static_cast<uint32_t>(std::stoul(argv[3])));
  }
  tandem::test::add_machine_context();
  const auto vendors = tr::available_vendors();
  auto has = [&](tr::Vendor v) { return std::find(vendors.begin(), vendors.end(), v) != vendors.end(); };
  std::vector<std::pair<tr::Vendor, tr::Vendor>> pairs;
  for (tr::Vendor a : {tr::Vendor::CycloneDds, tr::Vendor::FastDds})
    for (tr::Vendor b : {tr::Vendor::CycloneDds, tr::Vendor::FastDds})
      if (has(a) && has(b)) pairs.emplace_back(a, b);
  for (const auto& [a, b] : pairs) {
    const std::string name = std::string("state_to_command/") + tr::to_string(a) + "_to_" + tr::to_string(b);
    benchmark::RegisterBenchmark(name.c_str(), BM_StateToCommand, a, b)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
