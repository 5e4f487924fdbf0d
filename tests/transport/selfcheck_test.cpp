// The bus self-check over every linked vendor and every cross-vendor pair, in both modes.
#include <gtest/gtest.h>

#include "tandem/transport/selfcheck.hpp"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

namespace tandem::transport {
namespace {

class SelfCheck : public testing::TestWithParam<RunMode> {};

TEST_P(SelfCheck, EveryTopicArrivesOnEveryVendorAndPair) {
  SelfCheckOptions o;
  o.domain_id = test::test_domain();
  o.mode = GetParam();
  const SelfCheckReport report = run_bus_selfcheck(o);
  std::size_t dds = 0;
  for (Vendor v : available_vendors()) dds += v == Vendor::Local ? 0 : 1;
  const std::size_t pairs = available_vendors().size() + dds * (dds - (dds ? 1 : 0));
  EXPECT_EQ(report.rows.size(), pairs * default_topic_table().topics().size());
  EXPECT_TRUE(report.ok()) << report.to_text();
  for (const auto& row : report.rows) EXPECT_GT(row.sent, 0u) << row.topic;
  std::printf("%s", report.to_text().c_str());
}

INSTANTIATE_TEST_SUITE_P(Modes, SelfCheck, testing::Values(RunMode::Lockstep, RunMode::Async),
                         [](const testing::TestParamInfo<RunMode>& i) { return std::string(to_string(i.param)); });

TEST(SelfCheckOptionsTest, RefusesVendorsNotCompiledIn) {
  const auto vs = available_vendors();
  for (Vendor v : {Vendor::FastDds, Vendor::CycloneDds}) {
    if (std::find(vs.begin(), vs.end(), v) != vs.end()) continue;
    SelfCheckOptions o;
    o.vendors = {v};
    EXPECT_THROW(run_bus_selfcheck(o), TransportError);
  }
  SelfCheckOptions bad;
  bad.qos_file = "/nonexistent/profiles.xml";
  EXPECT_THROW(run_bus_selfcheck(bad), TransportError);
}

}  // namespace
}  // namespace tandem::transport
