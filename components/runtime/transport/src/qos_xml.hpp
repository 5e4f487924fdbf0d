// Internal to tandem_transport: the DDS-XML reader behind parse_qos_xml (qos_loader.hpp lists
// the accepted subset). It checks the grammar and the values of each profile as written and
// returns the profiles unresolved; base_name chains, completeness and the consistency rules
// are qos_loader.cpp's.
#pragma once
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/transport/qos.hpp"

namespace tandem::transport::qos_xml {

/// One field of a profile as written: set only if some element gave it, with that line.
template <class T>
struct Setting {
  std::optional<T> value;
  int line = 0;
};

/// A profile as written, before its base_name chain is applied.
struct Partial {
  std::string name;  // qualified "library::profile"
  std::string base;  // qualified, or empty
  int line = 0;
  int base_line = 0;
  Setting<Reliability> reliability;
  Setting<int64_t> max_blocking_time_ns;
  Setting<HistoryKind> history;
  Setting<int32_t> history_depth;
  Setting<Durability> durability;
  Setting<HistoryKind> ds_history_kind;
  Setting<int32_t> ds_history_depth;
  Setting<int64_t> deadline_ns;
  Setting<int64_t> lifespan_ns;
  Setting<LivelinessKind> liveliness;
  Setting<int64_t> liveliness_lease_ns;
  Setting<int32_t> max_samples;
  Setting<int32_t> max_instances;
  Setting<int32_t> max_samples_per_instance;
  Setting<DataRepresentation> representation;
  std::set<std::string> policies;  // policy elements present, for the completeness check
};

/// The profiles of `xml` in file order. Throws QosError naming `source`, the line, the profile
/// and the policy of the first element that breaks the subset.
std::vector<Partial> parse_profiles(std::string_view xml, const std::string& source);

}  // namespace tandem::transport::qos_xml
