// The Cyclone domain configuration: what the backend hands to dds_create_domain, what Cyclone
// actually applied (from its own configuration trace), that CYCLONEDDS_URI is never consulted,
// and how participants of one process share a domain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

#include "backends.hpp"
#include "cyclonedds_domain.hpp"
#include "cyclonedds_shm.hpp"
#include "cyclonedds_types.hpp"
#include "cyclonedds_test_util.hpp"
#include "dds/dds.h"
#include "tandem/msg/messages.hpp"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

namespace tandem {
namespace {

using namespace transport;

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

ParticipantOptions options(const std::string& name = "domain-test") { return cyctest::cyclone_options(name); }

// Creates the domain with the backend's configuration plus a tracing fragment and returns
// Cyclone's configuration trace: "config: Domain/...: value {sources}" lines.
std::string traced_config(const NetworkConfig& net, uint32_t domain, bool batch_writes = false) {
  const std::string log = "/tmp/tandem-cyc-config-" + std::to_string(::getpid()) + ".log";
  std::remove(log.c_str());
  const std::string cfg = cyclonedds::domain_config(net, batch_writes) +
                          ",<CycloneDDS><Domain id=\"any\"><Tracing><Verbosity>config</Verbosity><OutputFile>" + log +
                          "</OutputFile></Tracing></Domain></CycloneDDS>";
  const dds_entity_t d = dds_create_domain(domain, cfg.c_str());
  EXPECT_GT(d, 0) << dds_strretcode(d);
  const dds_entity_t p = dds_create_participant(domain, nullptr, nullptr);
  EXPECT_GT(p, 0);
  dds_delete(d);
  std::string text = slurp(log);
  std::remove(log.c_str());
  return text;
}

bool has_line(const std::string& trace, const std::string& key_value) {
  return trace.find("config: " + key_value + " {") != std::string::npos;
}

TEST(CycloneDomain, DefaultConfigurationIsPinnedToLoopback) {
  const std::string trace = traced_config(NetworkConfig{}, test::test_domain());
  ASSERT_FALSE(trace.empty());
  EXPECT_TRUE(has_line(trace, "Domain/General/Interfaces/NetworkInterface[@address]: 127.0.0.1")) << trace;
  EXPECT_TRUE(has_line(trace, "Domain/General/Interfaces/NetworkInterface[@multicast]: true"));
  // Multicast carries participant discovery only (spdp); data goes unicast (see cyclonedds_domain.cpp).
  EXPECT_TRUE(has_line(trace, "Domain/General/AllowMulticast/#text: spdp")) << trace;
  EXPECT_TRUE(has_line(trace, "Domain/Discovery/Peers/Peer[@Address]: 127.0.0.1"));
  EXPECT_TRUE(has_line(trace, "Domain/Discovery/ParticipantIndex/#text: auto"));
  EXPECT_TRUE(has_line(trace, "Domain/Discovery/MaxAutoParticipantIndex/#text: " +
                                  std::to_string(cyclonedds::kMaxAutoParticipantIndex)));
  // Vendor knobs of qos/vendor/cyclonedds.xml.
  EXPECT_TRUE(has_line(trace, "Domain/Internal/HeartbeatInterval/#text: 20 ms"));
  EXPECT_TRUE(has_line(trace, "Domain/Internal/NackDelay/#text: 5 ms"));
  EXPECT_TRUE(has_line(trace, "Domain/SharedMemory/Enable/#text: false"));
  // What Cyclone selected at run time.
  EXPECT_NE(trace.find("selected interfaces: lo "), std::string::npos);
  EXPECT_NE(trace.find("assuming multicast capable interface lo"), std::string::npos);
  EXPECT_EQ(trace.find("selected interfaces: eth"), std::string::npos);
}

TEST(CycloneDomain, UnicastOnlyConfigurationHasNoMulticast) {
  NetworkConfig net;
  net.multicast_on_interface = false;
  const std::string trace = traced_config(net, test::test_domain());
  EXPECT_TRUE(has_line(trace, "Domain/General/Interfaces/NetworkInterface[@multicast]: false")) << trace;
  EXPECT_TRUE(has_line(trace, "Domain/General/AllowMulticast/#text: false"));
  EXPECT_TRUE(has_line(trace, "Domain/Discovery/Peers/Peer[@Address]: 127.0.0.1"));
}

TEST(CycloneDomain, CycloneddsUriIsNeverConsulted) {
  // An interface that does not exist: a domain configured from this would fail to start.
  ASSERT_EQ(::setenv("CYCLONEDDS_URI",
                     "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"203.0.113.9\"/>"
                     "</Interfaces></General></Domain></CycloneDDS>",
                     1),
            0);
  // Control: a bare dds_create_participant creates its domain implicitly from CYCLONEDDS_URI,
  // and fails on it.
  const dds_entity_t implicit = dds_create_participant(test::test_domain(), nullptr, nullptr);
  EXPECT_LT(implicit, 0) << "the poisoned CYCLONEDDS_URI did not take effect for an implicit domain";
  if (implicit > 0) dds_delete(implicit);
  // The backend creates its domain explicitly: the variable plays no part.
  std::unique_ptr<Participant> p;
  ASSERT_NO_THROW(p = make_cyclonedds_participant(options()));
  auto w = p->create_writer<msg::Progress>("test/uri", QosProfile{});
  auto r = p->create_reader<msg::Progress>("test/uri", QosProfile{});
  EXPECT_TRUE(r);
  ::unsetenv("CYCLONEDDS_URI");
}

TEST(CycloneDomain, ParticipantsOfOneProcessShareTheDomain) {
  auto a = make_cyclonedds_participant(options("a"));
  auto b = make_cyclonedds_participant(options("b"));  // dds_create_domain would say "exists"
  auto c = make_cyclonedds_participant(options("c"));
  c.reset();
  b.reset();
  // The domain survives while one participant holds it, and is re-created after the last.
  auto w = a->create_writer<msg::Progress>("test/share", QosProfile{});
  w = {};
  a.reset();
  auto d = make_cyclonedds_participant(options("d"));
  EXPECT_EQ(d->vendor(), Vendor::CycloneDds);
  EXPECT_EQ(d->domain_id(), test::test_domain());
}

TEST(CycloneDomain, ADifferentNetworkForADomainInUseIsAnError) {
  auto a = make_cyclonedds_participant(options("a"));
  ParticipantOptions o = options("b");
  o.network.multicast_on_interface = false;
  try {
    make_cyclonedds_participant(o);
    FAIL() << "a second configuration for the same domain was accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("different network configuration"), std::string::npos) << e.what();
  }
}

// Write batching is a domain setting in Cyclone 0.10: Cyclone reads it from the backend's
// configuration, and every participant of the process on the domain must agree.
TEST(CycloneDomain, WriteBatchingIsADomainSettingAllParticipantsShare) {
  const std::string batched_trace = traced_config(NetworkConfig{}, test::test_domain(), true);
  EXPECT_TRUE(has_line(batched_trace, "Domain/Internal/WriteBatch/#text: true")) << batched_trace;
  EXPECT_TRUE(has_line(traced_config(NetworkConfig{}, test::test_domain()), "Domain/Internal/WriteBatch/#text: false"));
  ParticipantOptions batched = options("batched");
  batched.batch_writes = true;
  auto a = make_cyclonedds_participant(batched);
  auto w = a->create_writer<msg::Progress>("test/batch", QosProfile{});
  auto r = a->create_reader<msg::Progress>("test/batch", QosProfile{});
  msg::Progress p;
  p.component_id = 7;
  w.write(p);
  a->flush_writes();
  int got = 0;
  r.take_each([&](const msg::Progress& s) { got += s.component_id == 7; });
  EXPECT_EQ(got, 1);
  try {
    make_cyclonedds_participant(options("unbatched"));
    FAIL() << "a participant without batching joined a batching domain";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("write batching"), std::string::npos) << e.what();
  }
}

// iceoryx only with a RouDi for the run and same-host shared memory, never secured (checked on
// the configuration text: a domain with SharedMemory on and no RouDi waits for one).
TEST(CycloneDomain, SharedMemoryNeedsADaemonSameHostAndNoSecurity) {
  NetworkConfig net;
  EXPECT_FALSE(cyclonedds::uses_shared_memory(net, false));  // no RouDi: a lone tandem run
  EXPECT_EQ(cyclonedds::domain_config(net).find("<SharedMemory"), std::string::npos);
  net.shared_memory_daemon = true;
  EXPECT_TRUE(cyclonedds::uses_shared_memory(net, false));
  EXPECT_FALSE(cyclonedds::uses_shared_memory(net, true));  // secured: iceoryx has no protection
  const std::string on = cyclonedds::domain_config(net, false, true, 42);
  EXPECT_NE(on.find("<SharedMemory><Enable>true</Enable><Prefix>tandem_d42</Prefix>"), std::string::npos) << on;
  net.same_host_shared_memory = false;  // a deployment that names hosts, TANDEM_SHARED_MEMORY=off
  EXPECT_FALSE(cyclonedds::uses_shared_memory(net, false));
  EXPECT_TRUE(has_line(traced_config(NetworkConfig{}, test::test_domain()), "Domain/SharedMemory/Enable/#text: false"));
}

// RouDi's mempools: ascending, within iceoryx's 32, every fixed-size type fits one with its headers.
TEST(CycloneDomain, RouDiConfigHasAMempoolForEveryFixedSizeType) {
  const std::string toml = cyclonedds::roudi_config_toml(8);
  std::vector<std::size_t> sizes;
  for (std::size_t at = toml.find("size = "); at != std::string::npos; at = toml.find("size = ", at + 1))
    sizes.push_back(std::stoul(toml.substr(at + 7)));
  ASSERT_FALSE(sizes.empty()) << toml;
  EXPECT_LE(sizes.size(), 32u);
  EXPECT_TRUE(std::is_sorted(sizes.begin(), sizes.end())) << toml;
  for (const auto& t : cyclonedds::cyclone_types())
    if (t.descriptor->m_flagset & DDS_TOPIC_FIXED_SIZE)
      EXPECT_GE(sizes.back(), t.c_size + 96) << t.type_name;
  EXPECT_EQ(sizes.back(), 4u * 1024 * 1024);
}

TEST(CycloneDomain, ADomainCreatedOutsideTheBackendIsRefused) {
  // Pinned (never the vendor default, which would use eth0), but not the backend's string.
  NetworkConfig other;
  other.multicast_on_interface = false;
  const dds_entity_t foreign = dds_create_domain(test::test_domain(), cyclonedds::network_config_xml(other).c_str());
  ASSERT_GT(foreign, 0);
  EXPECT_THROW(make_cyclonedds_participant(options()), TransportError);
  dds_delete(foreign);
  EXPECT_NO_THROW(make_cyclonedds_participant(options()));
}

TEST(CycloneDomain, BadNetworkConfigAndDomainIdAreErrors) {
  ParticipantOptions o = options();
  o.network.interface_address = "127.0.0.1\"/><Peer address=\"10.0.0.1";
  EXPECT_THROW(make_cyclonedds_participant(o), TransportError);
  o = options();
  o.network.peers = {"bad peer"};
  EXPECT_THROW(make_cyclonedds_participant(o), TransportError);
  o = options();
  o.domain_id = 231;
  try {
    make_cyclonedds_participant(o);
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("domain id 231"), std::string::npos) << e.what();
  }
  o = options();
  o.network.interface_address = "198.51.100.77";  // not an address of this host
  EXPECT_THROW(make_cyclonedds_participant(o), TransportError);
}

}  // namespace
}  // namespace tandem
