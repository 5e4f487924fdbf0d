// The QoS profile loader: the shipped qos/profiles.xml against the specs (dds-runtime.md B.1.4,
// B.2.2), inheritance, and one test per kind of mistake, each checking that the error names the
// file, the profile, the policy and the line.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/qos_rules.hpp"
#include "tandem/transport/topics.hpp"

namespace tandem::transport {
namespace {

constexpr const char* kFile = "test_profiles.xml";

// A complete topic_qos body, so each mistake test changes one thing only.
std::string complete_policies(const std::string& extra = "", const std::string& history = "") {
  return (history.empty() ? "<history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>4</depth></history>\n" : history) +
         "<reliability><kind>RELIABLE_RELIABILITY_QOS</kind></reliability>\n"
         "<durability><kind>VOLATILE_DURABILITY_QOS</kind></durability>\n"
         "<deadline><period><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></period></deadline>\n"
         "<lifespan><duration><sec>1</sec><nanosec>500000000</nanosec></duration></lifespan>\n"
         "<liveliness><kind>AUTOMATIC_LIVELINESS_QOS</kind></liveliness>\n"
         "<resource_limits><max_samples>16</max_samples><max_instances>4</max_instances>"
         "<max_samples_per_instance>4</max_samples_per_instance></resource_limits>\n"
         "<representation><value><element>XCDR_DATA_REPRESENTATION</element></value></representation>\n" +
         extra;
}

std::string document(const std::string& profiles) {
  return "<?xml version=\"1.0\"?>\n<dds>\n<qos_library name=\"t\">\n" + profiles + "</qos_library>\n</dds>\n";
}

std::string profile(const std::string& name, const std::string& body, const std::string& attrs = "") {
  return "<qos_profile name=\"" + name + "\"" + attrs + ">\n<topic_qos>\n" + body + "</topic_qos>\n</qos_profile>\n";
}

// Parses and returns the error; fails the test if parsing succeeds.
QosError error_of(const std::string& xml) {
  try {
    parse_qos_xml(xml, kFile);
  } catch (const QosError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a QosError for:\n" << xml;
  return QosError(QosErrorKind::FileUnreadable, "", 0, "", "", "no error");
}

int line_of(const std::string& xml, const std::string& needle) {
  const auto pos = xml.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

void expect_names(const QosError& e, QosErrorKind kind, const std::string& profile, const std::string& policy, int line) {
  EXPECT_EQ(e.kind(), kind) << e.what();
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.profile(), profile) << e.what();
  EXPECT_EQ(e.policy(), policy) << e.what();
  if (line > 0) {
    EXPECT_EQ(e.line(), line) << e.what();
  }
  const std::string msg = e.what();
  EXPECT_NE(msg.find(kFile), std::string::npos) << msg;
  if (!profile.empty()) {
    EXPECT_NE(msg.find("'" + profile + "'"), std::string::npos) << msg;
  }
  if (!policy.empty()) {
    EXPECT_NE(msg.find("'" + policy + "'"), std::string::npos) << msg;
  }
}

TEST(QosLoader, CompleteProfileParsesWithEveryValue) {
  const std::string xml = document(profile("P", complete_policies()));
  const QosProfiles p = parse_qos_xml(xml, kFile);
  const QosProfile& q = p.at("t::P");
  EXPECT_EQ(q.name, "t::P");
  EXPECT_EQ(q.reliability, Reliability::Reliable);
  EXPECT_EQ(q.max_blocking_time_ns, 100'000'000);  // DDS default when only <kind> is given
  EXPECT_EQ(q.history, HistoryKind::KeepLast);
  EXPECT_EQ(q.history_depth, 4);
  EXPECT_EQ(q.durability_service_depth, 4);
  EXPECT_EQ(q.deadline_ns, kInfiniteNs);
  EXPECT_EQ(q.lifespan_ns, 1'500'000'000);
  EXPECT_EQ(q.liveliness_lease_ns, kInfiniteNs);
  EXPECT_EQ(q.max_samples, 16);
  EXPECT_EQ(q.max_instances, 4);
  EXPECT_EQ(q.max_samples_per_instance, 4);
}

TEST(QosLoader, BaseNameInheritanceOverridesFieldByField) {
  const std::string xml = document(
      profile("Base", complete_policies()) +
      profile("Deep", "<history><depth>2</depth></history><liveliness><lease_duration><sec>3</sec></lease_duration></liveliness>",
              " base_name=\"Base\"") +
      profile("Deeper", "<durability><kind>TRANSIENT_LOCAL_DURABILITY_QOS</kind></durability>", " base_name=\"t::Deep\""));
  const QosProfiles p = parse_qos_xml(xml, kFile);
  const QosProfile& d = p.at("t::Deeper");
  EXPECT_EQ(d.history, HistoryKind::KeepLast);  // from Base
  EXPECT_EQ(d.history_depth, 2);                // from Deep
  EXPECT_EQ(d.durability_service_depth, 2);     // mirrored
  EXPECT_EQ(d.liveliness, LivelinessKind::Automatic);
  EXPECT_EQ(d.liveliness_lease_ns, 3'000'000'000);
  EXPECT_EQ(d.durability, Durability::TransientLocal);
  EXPECT_EQ(d.lifespan_ns, 1'500'000'000);
  const auto leaves = p.leaf_names();
  EXPECT_EQ(leaves, std::vector<std::string>{"t::Deeper"});
}

TEST(QosLoader, IncompleteBaseIsAllowedButNotForTopics) {
  const std::string xml = document(profile("Base", "<reliability><kind>RELIABLE_RELIABILITY_QOS</kind></reliability>") +
                                   profile("Leaf", complete_policies(), " base_name=\"Base\""));
  const QosProfiles p = parse_qos_xml(xml, kFile);
  EXPECT_EQ(p.missing_policy("t::Base").value_or(""), "history");
  EXPECT_FALSE(p.missing_policy("t::Leaf"));
}

TEST(QosLoader, MalformedXml) {
  const std::string xml = "<dds>\n<qos_library name=\"t\">\n<qos_profile name=\"P\">\n</qos_library>\n</dds>\n";
  const QosError e = error_of(xml);
  EXPECT_EQ(e.kind(), QosErrorKind::MalformedXml) << e.what();
  EXPECT_GT(e.line(), 0) << e.what();
  EXPECT_NE(std::string(e.what()).find(kFile), std::string::npos);
}

TEST(QosLoader, UnknownPolicyElement) {
  const std::string xml = document(profile("P", complete_policies("<reliabilty><kind>RELIABLE_RELIABILITY_QOS</kind></reliabilty>\n")));
  expect_names(error_of(xml), QosErrorKind::UnknownElement, "t::P", "reliabilty", line_of(xml, "<reliabilty>"));
}

TEST(QosLoader, UnknownElementInsideAPolicy) {
  const std::string xml = document(profile(
      "P", complete_policies("", "<history><kind>KEEP_LAST_HISTORY_QOS</kind><dept>5</dept></history>\n")));
  expect_names(error_of(xml), QosErrorKind::UnknownElement, "t::P", "history.dept", line_of(xml, "<history>"));
}

TEST(QosLoader, WriterOrReaderQosIsNotInTheSubset) {
  const std::string xml = document("<qos_profile name=\"P\">\n<datawriter_qos/>\n</qos_profile>\n");
  expect_names(error_of(xml), QosErrorKind::UnknownElement, "t::P", "", line_of(xml, "<datawriter_qos"));
}

TEST(QosLoader, UnknownAttribute) {
  const std::string xml = document(profile("P", complete_policies(), " is_default_qos=\"true\""));
  expect_names(error_of(xml), QosErrorKind::UnknownAttribute, "t::P", "", line_of(xml, "<qos_profile"));
}

TEST(QosLoader, BadValues) {
  struct Case {
    std::string history;
    std::string extra;
    std::string policy;
  };
  const Case cases[] = {
      {"<history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>abc</depth></history>\n", "", "history.depth"},
      {"<history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>0</depth></history>\n", "", "history.depth"},
      {"<history><kind>KEEP_SOME_HISTORY_QOS</kind></history>\n", "", "history.kind"},
      {"", "<latency_budget><duration><sec>0</sec><nanosec>1000000000</nanosec></duration></latency_budget>\n",
       "latency_budget.duration.nanosec"},
      {"", "<destination_order><kind>BY_CHANCE</kind></destination_order>\n", "destination_order.kind"},
  };
  for (const Case& c : cases) {
    const std::string xml = document(profile("P", complete_policies(c.extra, c.history)));
    SCOPED_TRACE(c.policy);
    expect_names(error_of(xml), QosErrorKind::BadValue, "t::P", c.policy, 0);
  }
  // A bad value inside a duration names its line.
  const std::string xml = document(profile(
      "P", complete_policies("<latency_budget><duration>\n<sec>-1</sec></duration></latency_budget>\n")));
  expect_names(error_of(xml), QosErrorKind::BadValue, "t::P", "latency_budget.duration.sec", line_of(xml, "<sec>-1"));
  // Resource limits take integers or LENGTH_UNLIMITED only.
  std::string limits = complete_policies();
  limits.replace(limits.find("<max_samples>16"), 15, "<max_samples>many");
  expect_names(error_of(document(profile("P", limits))), QosErrorKind::BadValue, "t::P", "resource_limits.max_samples", 0);
}

TEST(QosLoader, UnknownBaseName) {
  const std::string xml = document(profile("P", complete_policies(), " base_name=\"t::Nope\""));
  const QosError e = error_of(xml);
  expect_names(e, QosErrorKind::UnknownBase, "t::P", "base_name", line_of(xml, "<qos_profile"));
  EXPECT_NE(std::string(e.what()).find("t::Nope"), std::string::npos);
}

TEST(QosLoader, BaseNameCycle) {
  const std::string xml = document(profile("A", complete_policies(), " base_name=\"B\"") +
                                   profile("B", "", " base_name=\"C\"") + profile("C", "", " base_name=\"A\""));
  const QosError e = error_of(xml);
  EXPECT_EQ(e.kind(), QosErrorKind::BaseCycle) << e.what();
  EXPECT_EQ(e.policy(), "base_name");
  EXPECT_NE(std::string(e.what()).find("t::A -> t::B -> t::C -> t::A"), std::string::npos) << e.what();
}

TEST(QosLoader, PoliciesNeitherVendorHonoursAreRefused) {
  struct Case {
    std::string xml_extra;
    std::string history;
    std::string policy;
  };
  const Case cases[] = {
      {"<time_based_filter><minimum_separation><sec>1</sec></minimum_separation></time_based_filter>\n", "",
       "time_based_filter"},
      {"<latency_budget><duration><sec>0</sec><nanosec>1000</nanosec></duration></latency_budget>\n", "",
       "latency_budget.duration"},
      {"<ownership><kind>EXCLUSIVE_OWNERSHIP_QOS</kind></ownership>\n", "", "ownership"},
      {"<transport_priority><value>3</value></transport_priority>\n", "", "transport_priority"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.policy);
    const std::string xml = document(profile("P", complete_policies(c.xml_extra, c.history)));
    expect_names(error_of(xml), QosErrorKind::UnsupportedPolicy, "t::P", c.policy, 0);
  }
  std::string transient = complete_policies();
  transient.replace(transient.find("VOLATILE_DURABILITY_QOS"), 23, "TRANSIENT_DURABILITY_QOS");
  expect_names(error_of(document(profile("P", transient))), QosErrorKind::UnsupportedPolicy, "t::P", "durability.kind", 0);
  std::string tl_keep_all = complete_policies("", "<history><kind>KEEP_ALL_HISTORY_QOS</kind></history>\n");
  tl_keep_all.replace(tl_keep_all.find("VOLATILE_DURABILITY_QOS"), 23, "TRANSIENT_LOCAL_DURABILITY_QOS");
  expect_names(error_of(document(profile("P", tl_keep_all))), QosErrorKind::UnsupportedPolicy, "t::P", "durability", 0);
}

TEST(QosLoader, VendorRefusalsNameTheVendor) {
  struct Case {
    std::string extra;
    std::string policy;
  };
  const Case cases[] = {
      {"<destination_order><kind>BY_SOURCE_TIMESTAMP_DESTINATIONORDER_QOS</kind></destination_order>\n",
       "destination_order.kind"},
      {"<presentation><access_scope>TOPIC_PRESENTATION_QOS</access_scope></presentation>\n", "presentation"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.policy);
    const QosError e = error_of(document(profile("P", complete_policies(c.extra))));
    expect_names(e, QosErrorKind::VendorRefusal, "t::P", c.policy, 0);
    EXPECT_NE(std::string(e.what()).find("Fast DDS 2.9"), std::string::npos) << e.what();
  }
  // Fast DDS refuses max_samples < max_instances * max_samples_per_instance.
  std::string limits = complete_policies();
  limits.replace(limits.find("<max_samples>16"), 15, "<max_samples>15");
  const QosError e = error_of(document(profile("P", limits)));
  expect_names(e, QosErrorKind::VendorRefusal, "t::P", "resource_limits.max_samples", 0);
  EXPECT_NE(std::string(e.what()).find("fastdds"), std::string::npos) << e.what();
}

TEST(QosLoader, MissingPolicyInALeafProfile) {
  std::string body = complete_policies();
  body.erase(body.find("<liveliness>"), std::string("<liveliness><kind>AUTOMATIC_LIVELINESS_QOS</kind></liveliness>\n").size());
  const std::string xml = document(profile("P", body));
  expect_names(error_of(xml), QosErrorKind::MissingPolicy, "t::P", "liveliness", 0);
  std::string partial_limits = complete_policies();
  partial_limits.erase(partial_limits.find("<max_instances>4</max_instances>"), 32);
  expect_names(error_of(document(profile("P", partial_limits))), QosErrorKind::MissingPolicy, "t::P", "resource_limits", 0);
}

TEST(QosLoader, DurabilityServiceMustMirrorHistory) {
  const std::string xml = document(profile(
      "P", complete_policies("<durability_service><history_kind>KEEP_LAST_HISTORY_QOS</history_kind>\n"
                             "<history_depth>3</history_depth></durability_service>\n")));
  expect_names(error_of(xml), QosErrorKind::Inconsistent, "t::P", "durability_service.history_depth",
               line_of(xml, "<history_depth>3"));
}

TEST(QosLoader, DepthAboveTheResourceLimitIsInconsistent) {
  const std::string xml =
      document(profile("P", complete_policies("", "<history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>5</depth></history>\n")));
  expect_names(error_of(xml), QosErrorKind::Inconsistent, "t::P", "history.depth", 0);
}

TEST(QosLoader, DuplicateProfile) {
  const std::string xml = document(profile("P", complete_policies()) + profile("P", complete_policies()));
  expect_names(error_of(xml), QosErrorKind::DuplicateProfile, "t::P", "", 0);
}

TEST(QosLoader, MissingProfileNamesTheFileAndWhatItHas) {
  const QosProfiles p = parse_qos_xml(document(profile("P", complete_policies())), kFile);
  try {
    p.at("t::Q");
    FAIL() << "expected MissingProfile";
  } catch (const QosError& e) {
    expect_names(e, QosErrorKind::MissingProfile, "t::Q", "", 0);
    EXPECT_NE(std::string(e.what()).find("t::P"), std::string::npos) << e.what();
  }
}

TEST(QosLoader, UnreadableFile) {
  try {
    load_qos_file("/nonexistent/tandem/profiles.xml");
    FAIL() << "expected FileUnreadable";
  } catch (const QosError& e) {
    EXPECT_EQ(e.kind(), QosErrorKind::FileUnreadable);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tandem/profiles.xml"), std::string::npos);
  }
}

// --- the shipped file ------------------------------------------------------------------------

TEST(ShippedProfiles, EmbeddedCopyIsTheSourceFile) {
  const char* src = std::getenv("TANDEM_SOURCE_DIR");
  ASSERT_NE(src, nullptr) << "TANDEM_SOURCE_DIR is set by tandem_add_gtest";
  std::ifstream in(std::string(src) + "/qos/profiles.xml", std::ios::binary);
  ASSERT_TRUE(in);
  std::ostringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), std::string(embedded_qos_xml())) << "rebuild: the embedded copy is stale";
  EXPECT_NO_THROW(load_qos_file(std::string(src) + "/qos/profiles.xml"));
}

TEST(ShippedProfiles, EveryTopicProfileExistsAndIsComplete) {
  EXPECT_NO_THROW(default_topic_table().check_profiles(default_qos_profiles()));
  // And every leaf profile is used by some topic (no dead profiles).
  for (const std::string& name : default_qos_profiles().leaf_names()) {
    bool used = false;
    for (const auto& t : default_topic_table().topics()) used = used || t.qos_lockstep == name || t.qos_async == name;
    EXPECT_TRUE(used) << name << " is used by no topic in idl/topics.json";
  }
}

// dds-runtime.md B.1.4: lock-step frames are reliable, transient-local, with explicit limits and
// AUTOMATIC liveliness without a DDS lease (Progress too: the membership's own lease is the
// crash detector, qos/profiles.xml).
TEST(ShippedProfiles, LockstepProfilesFollowTheLockstepProtocol) {
  int count = 0;
  for (const QosProfile& q : default_qos_profiles().all()) {
    if (q.name.rfind("lockstep::", 0) != 0 || q.name == "lockstep::Base") continue;
    ++count;
    SCOPED_TRACE(q.name);
    EXPECT_EQ(q.reliability, Reliability::Reliable);
    EXPECT_EQ(q.history, HistoryKind::KeepLast);
    EXPECT_EQ(q.durability, Durability::TransientLocal);
    EXPECT_EQ(q.durability_service_depth, q.history_depth);
    EXPECT_EQ(q.liveliness, LivelinessKind::Automatic);
    EXPECT_EQ(q.liveliness_lease_ns, kInfiniteNs);
    EXPECT_EQ(q.deadline_ns, kInfiniteNs);
    EXPECT_EQ(q.lifespan_ns, kInfiniteNs);
    EXPECT_NE(q.max_samples, kUnlimited);
    EXPECT_NE(q.max_instances, kUnlimited);
    EXPECT_EQ(q.max_samples_per_instance, q.history_depth);
  }
  EXPECT_EQ(count, 5);
  EXPECT_GE(default_qos_profiles().at("lockstep::Frame").history_depth, 2);
}

// dds-runtime.md B.2.2: best-effort state with deadlines, reliable commands with MANUAL_BY_TOPIC
// liveliness, transient-local track sets and configuration.
TEST(ShippedProfiles, AsyncProfilesFollowTheAsyncTable) {
  const auto& p = default_qos_profiles();
  const QosProfile& state = p.at("async::State");
  EXPECT_EQ(state.reliability, Reliability::BestEffort);
  EXPECT_EQ(state.durability, Durability::Volatile);
  EXPECT_EQ(state.history_depth, 1);
  EXPECT_NE(state.deadline_ns, kInfiniteNs);
  EXPECT_NE(state.lifespan_ns, kInfiniteNs);
  EXPECT_NE(state.liveliness_lease_ns, kInfiniteNs);
  const QosProfile& cmd = p.at("async::Command");
  EXPECT_EQ(cmd.reliability, Reliability::Reliable);
  EXPECT_LE(cmd.max_blocking_time_ns, 5'000'000);
  EXPECT_EQ(cmd.liveliness, LivelinessKind::ManualByTopic);
  EXPECT_EQ(cmd.liveliness_lease_ns, 150'000'000);
  EXPECT_EQ(cmd.deadline_ns, 50'000'000);
  EXPECT_EQ(p.at("async::Tracks").durability, Durability::TransientLocal);
  EXPECT_EQ(p.at("async::Config").durability, Durability::TransientLocal);
  EXPECT_EQ(p.at("async::Progress").liveliness, LivelinessKind::ManualByTopic);
  // Every topic's async deadline leaves room for at least two periods at its rate.
  for (const auto& t : default_topic_table().topics()) {
    const QosProfile& q = p.at(t.qos_async);
    if (t.rate_hz > 0 && q.deadline_ns != kInfiniteNs) {
      EXPECT_GE(q.deadline_ns, 2 * 1'000'000'000LL / t.rate_hz) << t.name << " with " << q.name;
    }
  }
}

}  // namespace
}  // namespace tandem::transport
