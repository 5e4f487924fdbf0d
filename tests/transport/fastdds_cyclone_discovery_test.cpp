// Discovery between the Fast DDS backend and a Cyclone DDS 0.10 participant pinned to
// 127.0.0.1 with multicast on lo (dds-runtime.md A.2.2 fix A), in both start orders, in one
// executable (both vendors in one binary, A.3). Cyclone sees the Fast writer and reader through
// its DCPSPublication / DCPSSubscription builtin topics, with the topic names and the unwrapped
// IDL type names; Fast only sends its endpoint announcements (SEDP) to participants it has
// discovered, so this proves SPDP works in both directions. Data exchange across vendors is the
// wire matrix's job (tests/interop).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <set>
#include <string>
#include <thread>
#include <utility>

#include <dds/dds.h>

#include "backends.hpp"
#include "fastdds_test_util.hpp"
#include "tandem/msg/messages.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

namespace {

using namespace tandem;
using namespace tandem::transport;
using namespace std::chrono_literals;

// The Cyclone side pinned the way the Cyclone backend pins it: loopback, multicast on lo.
constexpr const char* kCycloneConfig =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
    "<NetworkInterface address=\"127.0.0.1\" multicast=\"true\"/></Interfaces>"
    "<AllowMulticast>true</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
    "</Discovery></Domain></CycloneDDS>";

class CycloneObserver {
 public:
  explicit CycloneObserver(uint32_t domain) {
    unsetenv("CYCLONEDDS_URI");
    domain_ = dds_create_domain(domain, kCycloneConfig);
    if (domain_ < 0) throw std::runtime_error(std::string("dds_create_domain: ") + dds_strretcode(domain_));
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    if (participant_ < 0) throw std::runtime_error(std::string("dds_create_participant: ") + dds_strretcode(participant_));
    pubs_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    subs_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
    if (pubs_ < 0 || subs_ < 0) throw std::runtime_error("builtin readers");
  }
  ~CycloneObserver() { dds_delete(domain_); }

  // (topic, type) pairs of remote writers / readers seen so far.
  const std::set<std::pair<std::string, std::string>>& publications() { return poll(pubs_, pubs_seen_); }
  const std::set<std::pair<std::string, std::string>>& subscriptions() { return poll(subs_, subs_seen_); }

 private:
  const std::set<std::pair<std::string, std::string>>& poll(dds_entity_t rd, std::set<std::pair<std::string, std::string>>& seen) {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    for (;;) {
      const int n = dds_take(rd, samples, infos, 16, 16);
      if (n <= 0) break;
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        seen.emplace(ep->topic_name, ep->type_name);
      }
      dds_return_loan(rd, samples, n);
    }
    return seen;
  }

  dds_entity_t domain_ = 0, participant_ = 0, pubs_ = 0, subs_ = 0;
  std::set<std::pair<std::string, std::string>> pubs_seen_, subs_seen_;
};

struct FastSide {
  std::unique_ptr<Participant> participant;
  Writer<msg::Progress> writer;
  Reader<msg::VehicleState> reader;
  explicit FastSide(uint32_t domain) {
    ParticipantOptions o;
    o.vendor = Vendor::FastDds;
    o.domain_id = domain;
    o.name = "fastdds_cyclone_discovery";
    participant = make_fastdds_participant(o);
    const auto q = test::reliable_tl(1, "discovery::tl");
    writer = participant->create_writer<msg::Progress>("tandem/progress", q);
    reader = participant->create_reader<msg::VehicleState>("tandem/vehicle_state", q);
  }
};

void expect_cyclone_sees_fast(CycloneObserver& cyc, std::chrono::milliseconds budget) {
  const std::pair<std::string, std::string> pub{"tandem/progress", "tandem::msg::Progress"};
  const std::pair<std::string, std::string> sub{"tandem/vehicle_state", "tandem::msg::VehicleState"};
  const auto t0 = std::chrono::steady_clock::now();
  const bool ok = test::wait_until(
      [&] { return cyc.publications().count(pub) == 1 && cyc.subscriptions().count(sub) == 1; }, budget, 10ms);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0).count();
  std::string seen;
  for (const auto& [t, ty] : cyc.publications()) seen += " pub " + t + " : " + ty + ";";
  for (const auto& [t, ty] : cyc.subscriptions()) seen += " sub " + t + " : " + ty + ";";
  EXPECT_TRUE(ok) << "Cyclone did not discover the Fast DDS endpoints within " << budget.count() << " ms; saw:" << seen;
  std::printf("[ discovery ] Cyclone saw the Fast DDS writer and reader %lld ms after the Fast side was up\n", static_cast<long long>(ms));
}

TEST(FastddsCycloneDiscovery, CycloneStartedFirst) {
  const uint32_t domain = test::test_domain();
  CycloneObserver cyc(domain);
  std::this_thread::sleep_for(500ms);  // Cyclone's initial SPDP burst is over before Fast exists
  FastSide fast(domain);
  expect_cyclone_sees_fast(cyc, 5s);
}

TEST(FastddsCycloneDiscovery, FastStartedFirst) {
  const uint32_t domain = test::test_domain();
  FastSide fast(domain);
  std::this_thread::sleep_for(1000ms);  // Fast's initial announcements are over before Cyclone exists
  CycloneObserver cyc(domain);
  expect_cyclone_sees_fast(cyc, 5s);
}

}  // namespace
