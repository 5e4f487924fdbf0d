// libFuzzer target: the topic table reader (parse_topic_table, what idl/topics.json goes
// through), then the lookups the runtime makes. Oracle: a rejection is a TransportError naming
// the source; every topic of an accepted table is found by name and by type.
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topics.hpp"

using namespace tandem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string_view json(reinterpret_cast<const char*>(data), size);
  transport::TopicTable t;
  try {
    t = transport::parse_topic_table(json, "fuzz-topics.json");
  } catch (const transport::TransportError& e) {
    fuzz::expect_names(e, "fuzz-topics.json");
    return 0;
  }
  for (const auto& info : t.topics()) {
    if (t.find(info.name) != &info && t.find(info.name) == nullptr) fuzz::fuzz_fail("topic " + info.name + " not found");
    if (t.by_type(info.type_name).empty()) fuzz::fuzz_fail("type " + info.type_name + " not found");
    (void)info.writer_partitions(1);
    (void)info.reader_partitions();
  }
  try {
    t.check_profiles(transport::default_qos_profiles());
    for (const auto& info : t.topics()) {
      (void)t.qos(info.name, transport::RunMode::Lockstep, transport::default_qos_profiles());
      (void)t.qos(info.name, transport::RunMode::Async, transport::default_qos_profiles());
    }
  } catch (const transport::QosError& e) {
    // A profile the table names that the embedded file lacks: named by the table's source.
    fuzz::expect_names(e, "fuzz-topics.json");
  }
  return 0;
}
