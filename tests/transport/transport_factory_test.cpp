// The vendor factory: names, the compiled-in list, TANDEM_DDS, and refusals.
#include <gtest/gtest.h>

#include <cstdlib>

#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"

namespace tandem::transport {
namespace {

TEST(Factory, VendorNamesRoundTrip) {
  for (Vendor v : {Vendor::Local, Vendor::FastDds, Vendor::CycloneDds}) EXPECT_EQ(parse_vendor(to_string(v)), v);
  EXPECT_FALSE(parse_vendor("FastDDS"));
  EXPECT_FALSE(parse_vendor(""));
  EXPECT_FALSE(parse_vendor("rti"));
}

TEST(Factory, AvailableVendorsStartWithLocalAndMatchTheBuild) {
  const auto vs = available_vendors();
  ASSERT_FALSE(vs.empty());
  EXPECT_EQ(vs.front(), Vendor::Local);
#ifdef TANDEM_TEST_EXPECT_FASTDDS
  EXPECT_NE(std::find(vs.begin(), vs.end(), Vendor::FastDds), vs.end()) << "Fast DDS was built but is not linked";
#endif
#ifdef TANDEM_TEST_EXPECT_CYCLONEDDS
  EXPECT_NE(std::find(vs.begin(), vs.end(), Vendor::CycloneDds), vs.end()) << "Cyclone DDS was built but is not linked";
#endif
}

TEST(Factory, VendorFromEnv) {
  ::unsetenv("TANDEM_DDS");
  EXPECT_EQ(vendor_from_env(Vendor::Local), Vendor::Local);
  ::setenv("TANDEM_DDS", "", 1);
  EXPECT_EQ(vendor_from_env(Vendor::Local), Vendor::Local);
  ::setenv("TANDEM_DDS", "local", 1);
  EXPECT_EQ(vendor_from_env(Vendor::FastDds), Vendor::Local);
  ::setenv("TANDEM_DDS", "opensplice", 1);
  try {
    vendor_from_env(Vendor::Local);
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("opensplice"), std::string::npos) << e.what();
  }
  for (Vendor v : {Vendor::FastDds, Vendor::CycloneDds}) {
    ::setenv("TANDEM_DDS", to_string(v), 1);
    const auto vs = available_vendors();
    if (std::find(vs.begin(), vs.end(), v) != vs.end()) {
      EXPECT_EQ(vendor_from_env(Vendor::Local), v);
    } else {
      EXPECT_THROW(vendor_from_env(Vendor::Local), TransportError);
    }
  }
  ::unsetenv("TANDEM_DDS");
}

TEST(Factory, RefusesDomainsOutOfRangeAndMissingVendors) {
  for (Vendor v : {Vendor::Local, Vendor::FastDds, Vendor::CycloneDds}) {
    try {
      make_participant(ParticipantOptions{v, 233, "t", {}});
      FAIL() << to_string(v);
    } catch (const TransportError& e) {
      EXPECT_NE(std::string(e.what()).find("233"), std::string::npos) << e.what();
    }
  }
  const auto vs = available_vendors();
  for (Vendor v : {Vendor::FastDds, Vendor::CycloneDds}) {
    if (std::find(vs.begin(), vs.end(), v) == vs.end()) {
      try {
        make_participant(ParticipantOptions{v, 1, "t", {}});
        FAIL();
      } catch (const TransportError& e) {
        EXPECT_NE(std::string(e.what()).find("not compiled"), std::string::npos) << e.what();
      }
    }
  }
  auto p = make_participant(ParticipantOptions{Vendor::Local, 7, "t", {}});
  EXPECT_EQ(p->vendor(), Vendor::Local);
  EXPECT_EQ(p->domain_id(), 7u);
}

}  // namespace
}  // namespace tandem::transport
