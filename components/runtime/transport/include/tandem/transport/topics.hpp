// The topic table: idl/topics.json parsed and checked against the generated message types.
// A copy of idl/topics.json is embedded at build time (default_topic_table()); a path loads
// another file. Code takes topic names, types, keys, rates and QoS profile names from here;
// nobody retypes them.
//
// Strict: unknown or missing fields, wrong JSON types, duplicate names, a type that is not a
// topic type of tandem_msgs.idl (tandem::msg::TopicTypes), key fields that differ from the
// type's @key fields, or a profile name that is not "library::profile" are errors that name
// the file, the entry and the field.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/transport.hpp"

namespace tandem::transport {

/// The two run modes; each selects one QoS profile library (dds-runtime.md B.1.4, B.2.2).
enum class RunMode { Lockstep, Async };
std::optional<RunMode> parse_run_mode(std::string_view text);  // "lockstep" | "async"
const char* to_string(RunMode m);

struct TopicInfo {
  std::string name;              // "tandem/vehicle_state"
  std::string type_name;         // "tandem::msg::VehicleState"
  std::vector<std::string> key;  // @key field names in IDL order; empty = unkeyed
  int32_t rate_hz = 0;           // default publishing rate; 0 = on event
  std::string qos_lockstep;      // "lockstep::Frame"
  std::string qos_async;         // "async::State"
  // Who may publish it in a secured run (DDS Security permissions): component kinds
  // ("controller") and roles ("@member": every roster member, "@run_owner": the process that
  // publishes RunConfig, "@obstacle_source": an external identity made for injecting tracks).
  // Absent = not stated; `tandem security init` refuses a table with such a topic.
  std::optional<std::vector<std::string>> writers;
  // Partitioned by key (DDS Security: permissions restrict partitions, not key values): each
  // writer writes the instance of one key, in the partition partition_by_key + <key>
  // ("vehicle-1"), and readers read every such partition and the default one. Empty = the
  // topic lives in the default partition only.
  std::string partition_by_key;

  /// The partitions a writer of key `key` writes in: {partition_by_key + key}; {} if unpartitioned.
  std::vector<std::string> writer_partitions(uint32_t key) const;
  /// The partitions every reader reads: {"", partition_by_key + "*"}; {} if unpartitioned. The
  /// default partition keeps samples of writers that state none (replays, outside tools)
  /// visible; in a secured run no identity may publish the topic there (security_plan.cpp).
  std::vector<std::string> reader_partitions() const;

  const std::string& qos_profile(RunMode m) const { return m == RunMode::Lockstep ? qos_lockstep : qos_async; }
  TopicSpec spec() const { return TopicSpec{name, type_name}; }
  bool keyed() const { return !key.empty(); }
};

class TopicTable {
 public:
  const std::string& source() const { return source_; }
  const std::vector<TopicInfo>& topics() const { return topics_; }
  const TopicInfo* find(std::string_view name) const;
  /// Throws TransportError naming the table's source and the known names.
  const TopicInfo& at(std::string_view name) const;
  /// Every topic of that type (usually one).
  std::vector<const TopicInfo*> by_type(std::string_view type_name) const;
  /// The topic's QoS profile in `mode`, looked up in `profiles`.
  const QosProfile& qos(std::string_view topic, RunMode mode, const QosProfiles& profiles) const;
  /// Throws QosError(MissingProfile) naming both files if a profile the table names is missing.
  void check_profiles(const QosProfiles& profiles) const;

 private:
  friend TopicTable parse_topic_table(std::string_view json, const std::string& source);
  std::string source_;
  std::vector<TopicInfo> topics_;
};

TopicTable parse_topic_table(std::string_view json, const std::string& source);
TopicTable load_topic_table(const std::string& path);
/// The copy of idl/topics.json embedded at build time (parsed once).
const TopicTable& default_topic_table();
std::string_view embedded_topics_json();

/// The type names of tandem::msg::TopicTypes, in IDL order.
std::vector<std::string> topic_type_names();

}  // namespace tandem::transport
