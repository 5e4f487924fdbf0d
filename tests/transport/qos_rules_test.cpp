// The DDS rules over QosProfile: request-vs-offered matching, inconsistent policies, and the
// reader-side comparison used by the read-back test.
#include <gtest/gtest.h>

#include "tandem/transport/qos_rules.hpp"

namespace tandem::transport {
namespace {

QosProfile base() {
  QosProfile q;
  q.name = "t::Base";
  return q;
}

TEST(QosRules, RequestedVersusOffered) {
  const QosProfile b = base();
  EXPECT_FALSE(rxo_mismatch(b, b));
  auto w = b, r = b;
  w.reliability = Reliability::BestEffort;
  EXPECT_NE(rxo_mismatch(w, r).value_or("").find("reliability"), std::string::npos);
  EXPECT_FALSE(rxo_mismatch(r, w));  // a reliable writer serves a best-effort reader
  w = b;
  r.durability = Durability::TransientLocal;
  EXPECT_NE(rxo_mismatch(w, r).value_or("").find("durability"), std::string::npos);
  EXPECT_FALSE(rxo_mismatch(r, w));
  w = b, r = b;
  w.deadline_ns = 20;
  r.deadline_ns = 10;
  EXPECT_NE(rxo_mismatch(w, r).value_or("").find("deadline"), std::string::npos);
  EXPECT_FALSE(rxo_mismatch(r, w));
  w = b, r = b;
  r.liveliness = LivelinessKind::ManualByTopic;
  EXPECT_NE(rxo_mismatch(w, r).value_or("").find("liveliness"), std::string::npos);
  EXPECT_FALSE(rxo_mismatch(r, w));
  w = b, r = b;
  w.liveliness_lease_ns = 2;
  r.liveliness_lease_ns = 1;
  EXPECT_NE(rxo_mismatch(w, r).value_or("").find("lease"), std::string::npos);
  EXPECT_FALSE(rxo_mismatch(r, w));
  // History, resource limits and lifespan are not request-vs-offered.
  w = b, r = b;
  w.history_depth = 1;
  r.history_depth = 9;
  w.lifespan_ns = 5;
  r.max_samples = 3;
  EXPECT_FALSE(rxo_mismatch(w, r));
}

TEST(QosRules, InconsistentPolicies) {
  EXPECT_FALSE(qos_inconsistency(base()));
  auto q = base();
  q.history_depth = 0;
  EXPECT_NE(qos_inconsistency(q).value_or("").find("history.depth"), std::string::npos);
  q = base();
  q.history = HistoryKind::KeepAll;
  q.history_depth = 0;  // ignored by KEEP_ALL
  EXPECT_FALSE(qos_inconsistency(q));
  q = base();
  q.history_depth = 5;
  q.max_samples_per_instance = 4;
  EXPECT_NE(qos_inconsistency(q).value_or("").find("max_samples_per_instance"), std::string::npos);
  q = base();
  q.max_samples = 2;
  q.max_samples_per_instance = 3;
  EXPECT_NE(qos_inconsistency(q).value_or("").find("resource_limits.max_samples"), std::string::npos);
  q = base();
  q.max_instances = 0;
  EXPECT_NE(qos_inconsistency(q).value_or("").find("max_instances"), std::string::npos);
  q = base();
  q.deadline_ns = 0;
  EXPECT_NE(qos_inconsistency(q).value_or("").find("deadline"), std::string::npos);
  q = base();
  q.max_blocking_time_ns = -1;
  EXPECT_NE(qos_inconsistency(q).value_or("").find("max_blocking_time"), std::string::npos);
}

TEST(QosRules, ReaderComparisonIgnoresOnlyWriterPolicies) {
  auto a = base(), b = base();
  b.lifespan_ns = 7;
  b.durability_service_depth = 9;
  EXPECT_TRUE(same_reader_policies(a, b));
  EXPECT_FALSE(a.same_policies(b));
  b.history_depth = 3;
  EXPECT_FALSE(same_reader_policies(a, b));
  EXPECT_NE(describe(b).find("history=KEEP_LAST(3)"), std::string::npos) << describe(b);
}

// The DDS partition rule (DDS 1.4 2.2.3.13, as Cyclone 0.10 q_qosmatch.c implements it).
TEST(QosRules, PartitionsMatch) {
  using P = std::vector<std::string>;
  EXPECT_TRUE(partitions_match({}, {}));                              // both default
  EXPECT_TRUE(partitions_match({}, P{""}));                           // "" is the default partition
  EXPECT_FALSE(partitions_match(P{"vehicle-1"}, {}));                 // a reader of no partition: default only
  EXPECT_TRUE(partitions_match(P{"vehicle-1"}, P{"", "vehicle-*"}));  // the readers of vehicle states
  EXPECT_TRUE(partitions_match({}, P{"", "vehicle-*"}));
  EXPECT_FALSE(partitions_match(P{"vehicle-2"}, P{"vehicle-1"}));
  EXPECT_TRUE(partitions_match(P{"vehicle-2"}, P{"vehicle-1", "vehicle-2"}));
  EXPECT_TRUE(partitions_match(P{"vehicle-?"}, P{"vehicle-7"}));      // a pattern on either side
  EXPECT_FALSE(partitions_match(P{"vehicle-*"}, P{"vehicle-*"}));     // two patterns never match
  EXPECT_FALSE(partitions_match(P{"vehicle-*"}, {}));                 // the pattern does not match ""
  auto q = base();
  q.partitions = {"", "vehicle-*"};
  EXPECT_NE(describe(q).find("partitions='','vehicle-*'"), std::string::npos) << describe(q);
  EXPECT_FALSE(q.same_policies(base()));
}

}  // namespace
}  // namespace tandem::transport
