// security_probe: one participant of the DDS Security attack tests (tests/security/attacks.sh),
// as its own process, secured with an identity of a `tandem security init` directory or not at
// all. It is the attacker, the legitimate peer and the counting reader; nothing is mocked.
//
//   security_probe sub --dds V --domain D [--secure DIR --identity BASE]
//                      [--topics all|T,T...] [--report N]
//     Reads the topics (their lock-step QoS) until stdin closes. Prints "GOT topic=T marker=M n=N"
//     when the count of samples with header.run_id == M on T reaches N (--report), then
//     "RESULT topic=T samples=S matched=W marker.M=C ..." per topic.
//   (--half lower|upper: the identity of that handshake half instead of the vendor's own.)
//   security_probe pub --dds V --domain D [--secure ...] --topic T --marker M
//                      [--count N | --until-eof] [--match-timeout-s S]
//     Creates a writer (prints "RESULT writer=refused: <why>" and exits 3 if the vendor refuses
//     it), waits up to S for a matched reader, then writes samples with header.run_id = M every
//     --period-ms (10): N of them, or until stdin closes. Prints "WRITING" at the first write and
//     "RESULT writer=created matched=W written=N" at the end. --key K sets the samples' key
//     (vehicle_id, source_id; default 1); --partition P (repeatable) puts the writer in those
//     partitions (default: none, the default partition). Readers of a topic partitioned by key
//     read its reader partitions, as tandem's own readers do (idl/topics.json partition_by_key).
#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "security_plan.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topic_types.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"

namespace {

using namespace tandem;
using namespace tandem::transport;
using Clock = std::chrono::steady_clock;

bool stdin_closed(int timeout_ms) {
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (poll(&p, 1, timeout_ms) <= 0) return false;
  char buf[256];
  return read(STDIN_FILENO, buf, sizeof buf) <= 0;
}

template <class T>
uint64_t marker_of(const T& s) {
  if constexpr (requires { s.header.run_id; }) return s.header.run_id;
  return 0;
}

template <class T>
T make_sample(uint64_t marker, uint64_t i, uint32_t key) {
  T s{};
  if constexpr (requires { s.header.run_id; }) {
    s.header.run_id = marker;
    s.header.step = i;
  }
  if constexpr (requires { s.vehicle_id; }) s.vehicle_id = key;
  if constexpr (requires { s.source_id; }) s.source_id = key;
  if constexpr (requires { s.tracks.emplace_back(); }) s.tracks.emplace_back();  // one obstacle
  return s;
}

struct TopicCount {
  std::unique_ptr<ErasedReader> reader;
  std::size_t samples = 0;
  std::map<uint64_t, std::size_t> by_marker;
};

struct ProbeArgs {
  std::string role, dds, topics_arg = "all", topic, identity;
  std::optional<std::string> secure;
  uint32_t domain = 0;
  uint64_t marker = 0;
  std::size_t count = 0, report = 0;
  bool until_eof = false;
  double match_timeout_s = 30;
  int period_ms = 10;
  std::string half;
  uint32_t key = 1;
  std::vector<std::string> partitions;
};

QosProfile lockstep_qos(const std::string& topic) {
  static const QosProfiles profiles = load_qos_or_default(std::nullopt);
  return default_topic_table().qos(topic, RunMode::Lockstep, profiles);
}

// sub: reads the topics until stdin closes, printing GOT when a marker reaches --report samples,
// then one RESULT line per topic.
int run_sub(Participant& participant, const ProbeArgs& a) {
  const TopicTable& table = default_topic_table();
  std::vector<std::string> names;
  if (a.topics_arg == "all") {
    for (const auto& t : table.topics()) names.push_back(t.name);
  } else {
    std::stringstream ss(a.topics_arg);
    for (std::string t; std::getline(ss, t, ',');) names.push_back(t);
  }
  std::map<std::string, TopicCount> counts;
  std::map<std::string, std::function<void()>> takers;
  for (const auto& n : names) {
    const TopicInfo& info = table.at(n);
    with_topic_type(info.type_name, [&]<class T>(TypeTag<T>) {
      auto& c = counts[n];
      QosProfile rq = lockstep_qos(n);
      rq.partitions = info.reader_partitions();
      c.reader = participant.create_reader_erased(info.spec(), TypeOps::of<T>(), rq);
      takers[n] = [&c, n, report = a.report] {
        c.reader->take([&](const void* p) {
          ++c.samples;
          const uint64_t m = marker_of(*static_cast<const T*>(p));
          if (++c.by_marker[m] == report) std::cout << "GOT topic=" << n << " marker=" << m << " n=" << report << "\n";
        }, SIZE_MAX);
      };
    });
  }
  for (;;) {
    for (auto& [n, take] : takers) take();
    if (stdin_closed(5)) break;
  }
  for (auto& [n, take] : takers) take();
  for (auto& [n, c] : counts) {
    std::cout << "RESULT topic=" << n << " samples=" << c.samples << " matched=" << c.reader->status().matched_writers;
    for (const auto& [m, k] : c.by_marker) std::cout << " marker." << m << "=" << k;
    std::cout << "\n";
  }
  return 0;
}

// pub: writes --count samples (or until stdin closes) on --topic; RESULT says whether the writer
// was refused, and how many samples it wrote.
int run_pub(Participant& participant, const ProbeArgs& a) {
  const TopicInfo& info = default_topic_table().at(a.topic);
  int rc = 0;
  with_topic_type(info.type_name, [&]<class T>(TypeTag<T>) {
    std::unique_ptr<ErasedWriter> w;
    try {
      QosProfile wq = lockstep_qos(a.topic);
      wq.partitions = a.partitions;
      w = participant.create_writer_erased(info.spec(), TypeOps::of<T>(), wq);
    } catch (const TransportError& e) {
      std::cout << "RESULT writer=refused: " << e.what() << "\n";
      rc = 3;
      return;
    }
    const auto t0 = Clock::now();
    while (w->status().matched_readers == 0 && Clock::now() - t0 < std::chrono::duration<double>(a.match_timeout_s))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::size_t written = 0;
    for (;; ++written) {
      if (!a.until_eof && written == a.count) break;
      const T s = make_sample<T>(a.marker, written, a.key);
      w->write(&s);
      if (written == 0) std::cout << "WRITING\n";
      if (a.until_eof ? stdin_closed(a.period_ms)
                      : (std::this_thread::sleep_for(std::chrono::milliseconds(a.period_ms)), false)) {
        ++written;
        break;
      }
    }
    // Reliable delivery of the last samples needs the writer alive a moment longer; a pub
    // with --count stays until stdin closes.
    if (!a.until_eof)
      while (!stdin_closed(50)) {
      }
    std::cout << "RESULT writer=created matched=" << w->status().matched_readers << " written=" << written << "\n";
  });
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"security_probe: a secured or unsecured participant of the security attack tests"};
  ProbeArgs a;
  app.add_option("--key", a.key);
  app.add_option("--partition", a.partitions);
  app.add_option("role", a.role)->required()->check(CLI::IsMember({"pub", "sub"}));
  app.add_option("--dds", a.dds)->required()->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--domain", a.domain)->required();
  app.add_option("--secure", a.secure);
  app.add_option("--identity", a.identity);
  app.add_option("--topics", a.topics_arg);
  app.add_option("--topic", a.topic);
  app.add_option("--marker", a.marker);
  app.add_option("--count", a.count);
  app.add_option("--report", a.report);
  app.add_flag("--until-eof", a.until_eof);
  app.add_option("--match-timeout-s", a.match_timeout_s);
  app.add_option("--period-ms", a.period_ms);
  app.add_option("--half", a.half, "use the identity of this handshake half instead of the vendor's own")
      ->check(CLI::IsMember({"lower", "upper"}));
  CLI11_PARSE(app, argc, argv);
  std::cout.setf(std::ios::unitbuf);

  try {
    ParticipantOptions po;
    po.vendor = *parse_vendor(a.dds);
    po.domain_id = a.domain;
    po.name = a.identity.empty() ? "security-probe" : a.identity;
    if (a.secure && a.half.empty()) po.security = app::tool_security(*a.secure, a.identity, po.vendor);
    // --half: the identity of the other half, to show what the handshake order does.
    if (a.secure && !a.half.empty())
      po.security = security::check_identity(*a.secure, a.identity + "." + a.half, app::kGovernance);
    auto participant = make_participant(po);
    return a.role == "sub" ? run_sub(*participant, a) : run_pub(*participant, a);
  } catch (const std::exception& e) {
    std::cout << "RESULT error: " << e.what() << "\n";
    return 2;
  }
}
