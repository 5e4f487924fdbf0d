// libFuzzer target: the QoS profile XML loader (parse_qos_xml, what --qos FILE and the embedded
// qos/profiles.xml go through), then the lookups the backends make. Oracle: a rejection is a
// QosError naming the source; every leaf of an accepted file resolves.
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topics.hpp"

using namespace tandem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string_view xml(reinterpret_cast<const char*>(data), size);
  transport::QosProfiles p;
  try {
    p = transport::parse_qos_xml(xml, "fuzz.xml");
  } catch (const transport::QosError& e) {
    fuzz::expect_names(e, "fuzz.xml");
    if (e.file() != "fuzz.xml") fuzz::fuzz_fail("QosError::file() is " + e.file());
    return 0;
  }
  for (const auto& name : p.leaf_names()) {
    if (!p.find(name)) fuzz::fuzz_fail("leaf " + name + " not found");
    (void)p.at(name);
    (void)p.missing_policy(name);
  }
  try {
    transport::default_topic_table().check_profiles(p);
  } catch (const transport::QosError& e) {
    fuzz::expect_names(e, "fuzz.xml");
  }
  return 0;
}
