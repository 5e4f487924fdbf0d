// cyclonedds_probe: a helper process for the Cyclone backend's multi-process tests
// (cyclonedds_process_test.cpp). One participant per process, through the backend only.
//
//   cyclonedds_probe pub  --seed S --count N [net options]
//       Writes, per topic type, N random samples and one at its IDL bounds (reliable, keep-all,
//       transient-local) once every writer is matched; prints "MATCHED", then "WROTE"; then
//       stays until its stdin closes.
//   cyclonedds_probe sub  --seed S --count N [net options]
//       Takes until it holds all N+1 samples of every topic type, each bit-exact against the
//       same seeded generation; prints "OK <samples>" (exit 0) or "FAIL <why>" (exit 1).
//   cyclonedds_probe mesh --id I --expect K [net options]
//       Publishes Progress{component_id = I} (transient-local) and prints "SEEN-ALL" once it has
//       taken a Progress from each of the K ids 0..K-1; then stays until its stdin closes.
//   cyclonedds_probe stream-write --count N [net options]
//       Writes N Progress samples (volatile, KEEP_LAST 1: a path iceoryx takes) 0.25 ms apart,
//       from when a reader matches; prints "WROTE N"; then stays until its stdin closes.
//   cyclonedds_probe stream-read --count N [net options]
//       Takes until it holds all N, or at least N/2 (start-up losses allowed) and none came for
//       500 ms; prints "GOT k".
//
// net options: --interface ADDR (default 127.0.0.1), --no-peers, --unicast (no multicast),
// --iceoryx (NetworkConfig::shared_memory_daemon: the caller runs iox-roudi).
// The domain is tandem::test::test_domain() (TANDEM_TEST_DOMAIN from the parent).
// Every wait is bounded (--timeout-ms, default 20000); a timeout prints FAIL and exits 2.
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "backends.hpp"
#include "cyclonedds_test_util.hpp"
#include "tandem/transport/random_sample.hpp"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

using namespace tandem;
using namespace tandem::transport;
using Clock = std::chrono::steady_clock;

namespace {

struct Args {
  std::string mode;
  uint64_t seed = 1;
  int count = 20;
  int id = 0;
  int expect = 0;
  int timeout_ms = 20000;
  NetworkConfig net;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "cyclonedds_probe: %s\n", why.c_str());
  std::exit(64);
}

Args parse(int argc, char** argv) {
  if (argc < 2) usage("missing mode (pub|sub|mesh)");
  Args a;
  a.mode = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage("missing value for " + k);
      return argv[++i];
    };
    if (k == "--seed")
      a.seed = std::stoull(value());
    else if (k == "--count")
      a.count = std::stoi(value());
    else if (k == "--id")
      a.id = std::stoi(value());
    else if (k == "--expect")
      a.expect = std::stoi(value());
    else if (k == "--timeout-ms")
      a.timeout_ms = std::stoi(value());
    else if (k == "--interface")
      a.net.interface_address = value();
    else if (k == "--no-peers")
      a.net.peers.clear();
    else if (k == "--unicast")
      a.net.multicast_on_interface = false;
    else if (k == "--iceoryx")
      a.net.shared_memory_daemon = true;  // a RouDi runs: Cyclone's iceoryx path where Cyclone allows it
    else
      usage("unknown option " + k);
  }
  return a;
}

void say(const std::string& line) {
  std::cout << line << std::endl;  // flushed: the parent reads it through a pipe
}

[[noreturn]] void fail(int code, const std::string& why) {
  say("FAIL " + why);
  std::exit(code);
}

// Blocks until stdin reaches EOF (the parent closed it) or the timeout passes.
void linger(int timeout_ms) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  char buf[64];
  while (Clock::now() < deadline) {
    pollfd p{0, POLLIN, 0};
    if (::poll(&p, 1, 100) > 0) {
      if (::read(0, buf, sizeof buf) <= 0) return;
    }
  }
}

std::unique_ptr<Participant> make(const Args& a, const std::string& name) {
  ParticipantOptions o = cyctest::cyclone_options(name);
  o.network = a.net;
  return make_cyclonedds_participant(o);
}

// "tandem::msg::VehicleState" -> "probe/VehicleState" (DDS topic names have no ':').
std::string topic_of(const char* type_name) { return std::string("probe/") + (std::strrchr(type_name, ':') + 1); }

template <class T>
std::vector<T> expected(const Args& a, std::size_t type_index) {
  std::mt19937_64 rng(a.seed * 1000 + type_index);
  std::vector<T> v;
  for (int i = 0; i < a.count; ++i) {
    T s{};
    transport::fill_random(s, rng);
    v.push_back(s);
  }
  T big{};
  cyctest::fill_at_bound(big, rng, 2000);
  v.push_back(big);
  return v;
}

int run_pub(const Args& a) {
  auto pp = make(a, "probe-pub");
  const QosProfile qos = cyctest::reliable_keep_all("probe::ReliableKeepAll");
  std::vector<std::function<int32_t()>> matched;
  std::vector<std::function<void()>> write_all;
  std::vector<std::shared_ptr<void>> keep;
  std::size_t index = 0;
  cyctest::for_each_topic_type([&](auto tag) {
    using T = typename decltype(tag)::type;
    auto w = std::make_shared<Writer<T>>(pp->create_writer<T>(topic_of(T::kTypeName), qos));
    keep.push_back(w);
    matched.push_back([w] { return w->status().matched_readers; });
    write_all.push_back([w, samples = expected<T>(a, index)] {
      for (const T& s : samples) w->write(s);
    });
    ++index;
  });
  const auto deadline = Clock::now() + std::chrono::milliseconds(a.timeout_ms);
  for (;;) {
    bool all = true;
    for (auto& m : matched) all = all && m() >= 1;
    if (all) break;
    if (Clock::now() > deadline) fail(2, "writers not matched within the timeout");
    pp->notifier().wait_for(pp->notifier().generation(), std::chrono::milliseconds(20));
  }
  say("MATCHED");
  for (auto& w : write_all) w();
  say("WROTE");
  linger(60000);
  return 0;
}

int run_sub(const Args& a) {
  auto pp = make(a, "probe-sub");
  const QosProfile qos = cyctest::reliable_keep_all("probe::ReliableKeepAll");
  struct Check {
    std::function<std::size_t()> take;  // takes, checks, returns samples still missing
    std::string type;
  };
  std::vector<Check> checks;
  std::vector<std::shared_ptr<void>> keep;
  std::string error;
  std::size_t total = 0, index = 0;
  cyctest::for_each_topic_type([&](auto tag) {
    using T = typename decltype(tag)::type;
    auto r = std::make_shared<Reader<T>>(pp->create_reader<T>(topic_of(T::kTypeName), qos));
    auto want = std::make_shared<std::vector<T>>(expected<T>(a, index));
    auto used = std::make_shared<std::vector<bool>>(want->size(), false);
    keep.push_back(r);
    total += want->size();
    checks.push_back({[r, want, used, &error] {
                        for (const T& g : r->take()) {
                          bool found = false;
                          for (std::size_t i = 0; i < want->size() && !found; ++i)
                            if (!(*used)[i] && transport::bit_equal(g, (*want)[i])) (*used)[i] = found = true;
                          if (!found && error.empty()) error = std::string(T::kTypeName) + ": unexpected sample";
                        }
                        std::size_t missing = 0;
                        for (bool u : *used) missing += !u;
                        return missing;
                      },
                      T::kTypeName});
    ++index;
  });
  const auto deadline = Clock::now() + std::chrono::milliseconds(a.timeout_ms);
  uint64_t seen = pp->notifier().generation();
  for (;;) {
    std::size_t missing = 0;
    std::string first_missing;
    for (auto& c : checks) {
      const std::size_t m = c.take();
      if (m && first_missing.empty()) first_missing = c.type + " missing " + std::to_string(m);
      missing += m;
    }
    if (!error.empty()) fail(1, error);
    if (missing == 0) break;
    if (Clock::now() > deadline) fail(2, "timeout: " + first_missing);
    seen = pp->notifier().wait_for(seen, std::chrono::milliseconds(50));
  }
  say("OK " + std::to_string(total));
  return 0;
}

int run_mesh(const Args& a) {
  if (a.expect < 1 || a.id < 0 || a.id >= a.expect) usage("mesh needs --id in [0, --expect)");
  auto pp = make(a, "probe-mesh-" + std::to_string(a.id));
  QosProfile qos = cyctest::reliable_keep_all("probe::Mesh");
  qos.history = HistoryKind::KeepLast;
  qos.history_depth = 1;
  qos.durability_service_depth = 1;
  auto w = pp->create_writer<msg::Progress>("probe/mesh", qos);
  auto r = pp->create_reader<msg::Progress>("probe/mesh", qos);
  msg::Progress p{};
  p.component_id = static_cast<uint32_t>(a.id);
  p.state = msg::ProgressState::PROGRESS_READY;
  w.write(p);
  std::set<uint32_t> ids;
  const auto deadline = Clock::now() + std::chrono::milliseconds(a.timeout_ms);
  uint64_t seen = pp->notifier().generation();
  while (ids.size() < static_cast<std::size_t>(a.expect)) {
    for (const auto& s : r.take()) ids.insert(s.component_id);
    if (ids.size() >= static_cast<std::size_t>(a.expect)) break;
    if (Clock::now() > deadline)
      fail(2, "saw " + std::to_string(ids.size()) + " of " + std::to_string(a.expect) + " participants");
    seen = pp->notifier().wait_for(seen, std::chrono::milliseconds(50));
  }
  say("SEEN-ALL " + std::to_string(a.id));
  linger(60000);
  return 0;
}

QosProfile stream_qos() {
  QosProfile qos = cyctest::reliable_keep_all("probe::Stream");
  qos.history = HistoryKind::KeepLast;
  qos.history_depth = 1;
  qos.durability = Durability::Volatile;
  qos.durability_service_depth = 1;
  return qos;
}

int run_stream_write(const Args& a) {
  auto pp = make(a, "probe-stream-w");
  auto w = pp->create_writer<msg::Progress>("probe/stream", stream_qos());
  const auto deadline = Clock::now() + std::chrono::milliseconds(a.timeout_ms);
  while (w.status().matched_readers < 1) {
    if (Clock::now() > deadline) fail(2, "no reader matched");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  msg::Progress p{};
  for (int i = 0; i < a.count; ++i) {
    p.last_completed_step = i;
    w.write(p);
    std::this_thread::sleep_for(std::chrono::microseconds(250));
  }
  say("WROTE " + std::to_string(a.count));
  linger(60000);
  return 0;
}

int run_stream_read(const Args& a) {
  auto pp = make(a, "probe-stream-r");
  auto r = pp->create_reader<msg::Progress>("probe/stream", stream_qos());
  std::set<uint64_t> steps;
  const auto deadline = Clock::now() + std::chrono::milliseconds(a.timeout_ms);
  uint64_t seen = pp->notifier().generation();
  auto last_new = Clock::now();
  while (steps.size() < static_cast<std::size_t>(a.count)) {
    const std::size_t before = steps.size();
    for (const auto& s : r.take()) steps.insert(static_cast<uint64_t>(s.last_completed_step));
    if (steps.size() > before) last_new = Clock::now();
    if (steps.size() >= static_cast<std::size_t>(a.count / 2) && Clock::now() - last_new > std::chrono::milliseconds(500))
      break;
    if (Clock::now() > deadline) fail(2, "got " + std::to_string(steps.size()) + " of " + std::to_string(a.count));
    seen = pp->notifier().wait_for(seen, std::chrono::milliseconds(50));
  }
  say("GOT " + std::to_string(steps.size()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  try {
    if (a.mode == "pub") return run_pub(a);
    if (a.mode == "sub") return run_sub(a);
    if (a.mode == "mesh") return run_mesh(a);
    if (a.mode == "stream-write") return run_stream_write(a);
    if (a.mode == "stream-read") return run_stream_read(a);
  } catch (const std::exception& e) {
    fail(3, std::string("exception: ") + e.what());
  }
  usage("unknown mode " + a.mode);
}
