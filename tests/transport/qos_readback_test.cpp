// Each QoS profile of qos/profiles.xml, read back from the entities that each vendor creates
// (qos_readback: dds_get_qos / get_qos() on the vendor's own writer and reader), equals the file:
// every policy for the writer, every reader policy for the reader.
#include <gtest/gtest.h>

#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/qos_rules.hpp"
#include "tandem/transport/topic_types.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/vendor.hpp"
#include "transport_test_util.hpp"

namespace tandem::test {
namespace {

using transport::QosProfile;
using transport::Vendor;

std::vector<std::string> leaf_profiles() { return transport::default_qos_profiles().leaf_names(); }

// A topic of the table that uses `profile` in some mode (every leaf is used: see
// ShippedProfiles.EveryTopicProfileExistsAndIsComplete).
const transport::TopicInfo* topic_using(const std::string& profile) {
  for (const auto& t : transport::default_topic_table().topics())
    if (t.qos_lockstep == profile || t.qos_async == profile) return &t;
  return nullptr;
}

class QosReadback : public testing::TestWithParam<std::tuple<Vendor, std::string>> {};

TEST_P(QosReadback, WriterAndReaderQosEqualTheFile) {
  const auto& [vendor, name] = GetParam();
  const QosProfile& file = transport::default_qos_profiles().at(name);
  const transport::TopicInfo* topic = topic_using(name);
  ASSERT_NE(topic, nullptr) << name;
  auto p = make_test_participant(vendor, "qos_readback");
  QosProfile w_back, r_back;
  ASSERT_TRUE(transport::with_topic_type(topic->type_name, [&](auto tag) {
    using T = typename decltype(tag)::type;
    auto w = p->create_writer<T>(unique_topic("w"), file);
    auto r = p->create_reader<T>(unique_topic("r"), file);
    w_back = w.qos_readback();
    r_back = r.qos_readback();
  }));
  EXPECT_TRUE(w_back.same_policies(file)) << "writer\n  file:     " << transport::describe(file)
                                           << "\n  readback: " << transport::describe(w_back);
  // A DataReader has no lifespan or durability_service policy (qos_rules.hpp), so a reader is
  // compared on the policies it has.
  EXPECT_TRUE(transport::same_reader_policies(r_back, file)) << "reader\n  file:     " << transport::describe(file)
                                           << "\n  readback: " << transport::describe(r_back);
}

INSTANTIATE_TEST_SUITE_P(Profiles, QosReadback,
                         testing::Combine(testing::ValuesIn(transport::available_vendors()),
                                          testing::ValuesIn(leaf_profiles())),
                         [](const testing::TestParamInfo<std::tuple<Vendor, std::string>>& info) {
                           std::string n = std::string(transport::to_string(std::get<0>(info.param))) + "_" +
                                           std::get<1>(info.param);
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace tandem::test
