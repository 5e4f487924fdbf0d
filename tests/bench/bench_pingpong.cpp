// bench_pingpong: one-way latency of a lock-step frame through the project's transport, for
// tests/bench/bench_speed.py (next to Cyclone's own ddsperf ping-pong of the same size).
//
//   bench_pingpong ping|pong --dds fastdds|cyclonedds --domain D [--count N] [--warmup W]
//
// Two processes, ping and pong. Ping writes a VehicleState (240 bytes of CDR, the lock-step
// frame the helicopters send every step) on bench/ping with the lockstep::Frame profile and
// waits for the echo on bench/pong; pong echoes each sample from its own wait loop. Both wait
// the way the lock-step executor waits: on the participant's Notifier (a condition variable
// the vendor's listener signals), then take(). So the figure is a vendor hop plus the
// project's wake-up and conversion, the cost a lock-step step pays per hop on its critical path.
//
// Ping prints one JSON line: round trips, timeouts, and the one-way latency (RTT / 2) median,
// p90, p99 in microseconds. Pong exits after the final sample (step = UINT64_MAX) or 60 s idle.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <thread>
#include <vector>

#include "tandem/msg/messages.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"

namespace {

using namespace tandem;
using Clock = std::chrono::steady_clock;
constexpr uint64_t kLast = std::numeric_limits<uint64_t>::max();

bool wait_matched(transport::Participant& p, transport::Writer<msg::VehicleState>& w,
                  transport::Reader<msg::VehicleState>& r) {
  const auto until = Clock::now() + std::chrono::seconds(30);
  while (Clock::now() < until) {
    const uint64_t gen = p.notifier().generation();
    if (w.status().matched_readers > 0 && r.status().matched_writers > 0) return true;
    p.notifier().wait_for(gen, std::chrono::milliseconds(20));
  }
  return false;
}

/// Waits for a sample with header.step == step (earlier ones are dropped); false on timeout.
bool await_step(transport::Participant& p, transport::Reader<msg::VehicleState>& r, uint64_t step,
                std::chrono::milliseconds timeout, msg::VehicleState* got = nullptr) {
  const auto until = Clock::now() + timeout;
  for (;;) {
    const uint64_t gen = p.notifier().generation();
    bool found = false;
    r.take_each([&](const msg::VehicleState& s) {
      if (s.header.step == step || (step == kLast)) {
        found = true;
        if (got) *got = s;
      }
    });
    if (found) return true;
    const auto now = Clock::now();
    if (now >= until) return false;
    p.notifier().wait_for(gen, until - now);
  }
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_pingpong: one-way latency of a lock-step frame through the transport"};
  std::string role, dds;
  uint32_t domain = 0;
  std::size_t count = 5000, warmup = 200;
  app.add_option("role", role, "ping | pong")->required()->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--dds", dds, "fastdds | cyclonedds")->required()->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--domain", domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  app.add_option("--count", count, "timed round trips (default 5000)")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "untimed round trips first (default 200)");
  CLI11_PARSE(app, argc, argv);
  try {
    transport::ParticipantOptions po;
    po.vendor = *transport::parse_vendor(dds);
    po.domain_id = domain;
    po.name = "bench_" + role;
    auto p = transport::make_participant(po);
    const transport::QosProfile& qos = transport::default_qos_profiles().at("lockstep::Frame");
    const bool ping = role == "ping";
    auto w = p->create_writer<msg::VehicleState>(ping ? "bench/ping" : "bench/pong", qos);
    auto r = p->create_reader<msg::VehicleState>(ping ? "bench/pong" : "bench/ping", qos);
    if (!wait_matched(*p, w, r)) {
      std::fprintf(stderr, "bench_pingpong %s: no match within 30 s\n", role.c_str());
      return 1;
    }
    msg::VehicleState s;
    s.vehicle_id = 1;
    if (!ping) {
      for (;;) {
        msg::VehicleState got;
        if (!await_step(*p, r, kLast, std::chrono::seconds(60), &got)) return 1;
        w.write(got);
        if (got.header.step == kLast) {
          std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the last echo leave
          return 0;
        }
      }
    }
    std::vector<double> one_way_us;
    one_way_us.reserve(count);
    std::size_t timeouts = 0;
    for (uint64_t i = 0; i < warmup + count; ++i) {
      s.header.step = i;
      const auto t0 = Clock::now();
      w.write(s);
      if (!await_step(*p, r, i, std::chrono::milliseconds(1000))) {
        ++timeouts;
        continue;
      }
      if (i >= warmup) one_way_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / 2);
    }
    s.header.step = kLast;
    w.write(s);
    await_step(*p, r, kLast, std::chrono::milliseconds(2000));
    std::printf("{\"vendor\": \"%s\", \"round_trips\": %zu, \"timeouts\": %zu, \"one_way_us_p50\": %.2f, "
                "\"one_way_us_p90\": %.2f, \"one_way_us_p99\": %.2f}\n",
                dds.c_str(), one_way_us.size(), timeouts, percentile(one_way_us, 0.5), percentile(one_way_us, 0.9),
                percentile(one_way_us, 0.99));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pingpong %s: %s\n", role.c_str(), e.what());
    return 1;
  }
  return 0;
}
