// tandem_wire_probe: one side of a cross-vendor wire test, as its own process.
//
//   tandem_wire_probe pub|sub --dds V --topic NAME --profile P --count N --seed S --domain D
//                     --timeout-s T [--instances K] [--qos FILE] [--expect delivered|no_match]
//                     [--handshake] [--settle-ms M]
//
// The publisher writes samples 0..N-1 of the seeded stream (sample_plan.hpp: every field
// random within its IDL bounds, keys spread over K instances). The subscriber regenerates the
// same samples from the seed and checks that exactly those arrived, in order per instance,
// each bit-equal (fill_random / bit_equal). N may not exceed what the profile guarantees to
// deliver (KEEP_LAST depth per instance, resource limits).
//
// Start-up race (dds-runtime.md A.2.1-2.2: across vendors the reader side matches up to ~1 s
// after the writer side, and a volatile writer's samples in that window are lost):
// - with --handshake, the subscriber prints "MATCHED" once its reader has matched, and the
//   publisher starts only after its writer has matched AND it has read "go" on stdin (the
//   test driver relays one to the other). A match is not enough (make_sync_sample says why),
//   so the publisher then repeats a sync sample every 50 ms until it reads "synced", which the
//   driver relays from the subscriber's "SYNCED" on the first sync sample it receives. Only
//   then does it write the planned stream, and it stays until stdin closes;
// - without it, the publisher waits for its writer match plus --settle-ms (default 2000 ms),
//   then stays until the reader leaves or the timeout passes.
//
// Output: one line "RESULT ..." with the outcome; exit 0 when the outcome is --expect.
// Outcomes: sub: delivered | no_match | partial; pub: published | no_match | failed.
#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include "sample_plan.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topic_types.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"

namespace {

using namespace tandem::transport;
using Clock = std::chrono::steady_clock;

struct Args {
  std::string role;
  std::string dds;
  std::string topic;
  std::string profile;
  std::size_t count = 0;
  uint64_t seed = 1;
  uint32_t domain = 0;
  double timeout_s = 20;
  std::size_t instances = 4;
  std::optional<std::string> qos_file;
  std::string expect = "delivered";
  bool handshake = false;
  int settle_ms = 2000;
};

// Reads stdin without blocking longer than `ms`: returns a line, "" for nothing yet, or
// nullopt at end of file.
std::optional<std::string> poll_stdin_line(int ms, std::string& buffer, bool& eof) {
  if (auto nl = buffer.find('\n'); nl != std::string::npos) {
    std::string line = buffer.substr(0, nl);
    buffer.erase(0, nl + 1);
    return line;
  }
  if (eof) return std::nullopt;
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (::poll(&p, 1, ms) > 0) {
    char chunk[256];
    const ssize_t n = ::read(STDIN_FILENO, chunk, sizeof chunk);
    if (n <= 0) {
      eof = true;
      return buffer.empty() ? std::nullopt : std::optional<std::string>(std::exchange(buffer, std::string()));
    }
    buffer.append(chunk, static_cast<std::size_t>(n));
  }
  return std::string();
}

template <class T>
int run_pub(const Args& a, Participant& p, const TopicInfo& topic, const QosProfile& qos, detail::SamplePlan plan) {
  Writer<T> w = p.create_writer<T>(topic.name, qos);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(a.timeout_s));
  std::string buffer;
  bool eof = false, go = !a.handshake, matched = false;
  while (Clock::now() < deadline && !(matched && go)) {
    matched = matched || w.status().matched_readers > 0;
    if (a.handshake) {
      auto line = poll_stdin_line(20, buffer, eof);
      if (!line) break;  // the driver gave up (no match expected or the reader is gone)
      if (*line == "go") go = true;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  std::string failure;
  std::size_t sent = 0, sync_sent = 0;
  if (matched && go) {
    try {
      if (a.handshake) {
        const T sync = detail::make_sync_sample<T>(a.seed);
        bool synced = false;
        auto next_write = Clock::now();
        while (!synced && Clock::now() < deadline) {
          if (Clock::now() >= next_write) {
            w.write(sync);
            ++sync_sent;
            next_write += std::chrono::milliseconds(50);
          }
          auto line = poll_stdin_line(10, buffer, eof);
          if (!line) break;  // the driver gave up
          synced = *line == "synced";
        }
        if (!synced) failure = "the reader confirmed none of " + std::to_string(sync_sent) + " sync samples";
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(a.settle_ms));
      }
      for (std::size_t i = 0; failure.empty() && i < plan.count; ++i, ++sent)
        w.write(detail::make_sample<T>(a.seed, i, plan.instances));
    } catch (const std::exception& e) {
      failure = e.what();
    }
    // Stay until the reader is done: reliable repairs need the writer alive.
    if (a.handshake) {
      while (Clock::now() < deadline && poll_stdin_line(50, buffer, eof)) {
      }
    } else {
      while (Clock::now() < deadline && w.status().matched_readers > 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  const WriterStatus st = w.status();
  const std::string outcome = !failure.empty() ? "failed" : matched ? "published" : "no_match";
  const bool pass = a.expect == "no_match" ? outcome == "no_match" : outcome == "published";
  std::printf("RESULT pub writer=%s topic=%s profile=%s sent=%zu/%zu sync_samples=%zu matched=%s incompatible_qos=%d outcome=%s expect=%s%s%s: %s\n",
              a.dds.c_str(), topic.name.c_str(), qos.name.c_str(), sent, plan.count, sync_sent, matched ? "yes" : "no",
              st.incompatible_qos_total, outcome.c_str(), a.expect.c_str(), failure.empty() ? "" : " error=",
              failure.c_str(), pass ? "PASS" : "FAIL");
  std::fflush(stdout);
  return pass ? 0 : 1;
}

template <class T>
int run_sub(const Args& a, Participant& p, const TopicInfo& topic, const QosProfile& qos, detail::SamplePlan plan) {
  Reader<T> r = p.create_reader<T>(topic.name, qos);
  detail::SampleChecker<T> checker(a.seed, plan);
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(a.timeout_s));
  bool matched = false, synced = false;
  std::optional<Clock::time_point> incompatible_at, complete_at;
  uint64_t gen = p.notifier().generation();
  while (Clock::now() < deadline) {
    const ReaderStatus st = r.status();
    if (st.matched_writers > 0 && !matched) {
      matched = true;
      std::printf("MATCHED\n");
      std::fflush(stdout);
    }
    r.take_each([&](const T& s) { checker.consume(s); });
    if (checker.synced() && !synced) {
      synced = true;
      std::printf("SYNCED\n");
      std::fflush(stdout);
    }
    const auto now = Clock::now();
    if (checker.complete() && !complete_at) complete_at = now;
    // A short grace after the last sample, so duplicates show up.
    if (complete_at && now - *complete_at > std::chrono::milliseconds(200)) break;
    if (st.incompatible_qos_total > 0 && !incompatible_at) incompatible_at = now;
    // Discovery of this pair is over once a vendor reports the incompatibility; wait one more
    // second for a match that must not come.
    if (a.expect == "no_match" && incompatible_at && !matched && now - *incompatible_at > std::chrono::seconds(1)) break;
    gen = p.notifier().wait_for(gen, std::chrono::milliseconds(20));
  }
  const ReaderStatus st = r.status();
  std::string outcome;
  if (checker.exact() && matched) {
    outcome = "delivered";
  } else if (!matched && checker.received() == 0) {
    outcome = "no_match";
  } else {
    outcome = "partial";
  }
  const bool pass = outcome == a.expect;
  const double secs = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf(
      "RESULT sub reader=%s topic=%s profile=%s received=%zu/%zu valid=%zu instances=%zu matched=%s "
      "incompatible_qos=%d outcome=%s expect=%s time=%.2fs%s%s: %s\n",
      a.dds.c_str(), topic.name.c_str(), qos.name.c_str(), checker.received(), plan.count, checker.valid(),
      plan.instances, matched ? "yes" : "no", st.incompatible_qos_total, outcome.c_str(), a.expect.c_str(), secs,
      checker.first_error().empty() ? "" : " first_error=", checker.first_error().c_str(), pass ? "PASS" : "FAIL");
  std::fflush(stdout);
  return pass ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app{"tandem_wire_probe: one side of a cross-vendor wire test"};
  app.add_option("role", a.role, "pub or sub")->required()->check(CLI::IsMember({"pub", "sub"}));
  app.add_option("--dds", a.dds, "vendor: fastdds, cyclonedds or local")->required();
  app.add_option("--topic", a.topic, "topic name from idl/topics.json")->required();
  app.add_option("--profile", a.profile, "QoS profile library::name")->required();
  app.add_option("--count", a.count, "samples to send / expect")->required();
  app.add_option("--seed", a.seed, "sample stream seed")->required();
  app.add_option("--domain", a.domain, "DDS domain id")->required();
  app.add_option("--timeout-s", a.timeout_s, "give up after this many seconds")->required();
  app.add_option("--instances", a.instances, "instances for keyed topics (default 4)");
  app.add_option("--qos", a.qos_file, "QoS profile file (default: the embedded qos/profiles.xml)");
  app.add_option("--expect", a.expect, "expected outcome")->check(CLI::IsMember({"delivered", "no_match"}));
  app.add_flag("--handshake", a.handshake, "sub prints MATCHED; pub writes after reading 'go' on stdin");
  app.add_option("--settle-ms", a.settle_ms, "without --handshake: wait after the writer match (default 2000)");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto vendor = parse_vendor(a.dds);
    if (!vendor) throw TransportError("--dds '" + a.dds + "' names no vendor (local, fastdds, cyclonedds)");
    const TopicInfo& topic = default_topic_table().at(a.topic);
    const QosProfiles profiles = load_qos_or_default(a.qos_file);
    const QosProfile& qos = profiles.at(a.profile);
    const detail::SamplePlan plan = detail::plan_samples(topic.keyed(), qos, a.count, a.instances);
    if (plan.count != a.count) {
      throw TransportError("--count " + std::to_string(a.count) + " exceeds what profile " + qos.name + " guarantees for " +
                           topic.name + " over " + std::to_string(plan.instances) + " instance(s): at most " +
                           std::to_string(plan.count));
    }
    auto participant = make_participant(ParticipantOptions{*vendor, a.domain, "tandem_wire_probe_" + a.role, {}});
    int rc = 1;
    with_topic_type(topic.type_name, [&](auto tag) {
      using T = typename decltype(tag)::type;
      rc = a.role == "pub" ? run_pub<T>(a, *participant, topic, qos, plan) : run_sub<T>(a, *participant, topic, qos, plan);
    });
    return rc;
  } catch (const std::exception& e) {
    std::printf("RESULT %s error: %s: FAIL\n", a.role.c_str(), e.what());
    return 1;
  }
}
