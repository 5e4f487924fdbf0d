// Loads qos/profiles.xml: named, vendor-neutral QoS profiles in a strict subset of the OMG
// DDS-XML qos_library format (dds-runtime.md B.3), into QosProfile values.
//
// The subset:
//   <dds>                                   (xmlns / xsi attributes allowed, nothing else)
//     <qos_library name="lockstep">
//       <qos_profile name="Frame" base_name="lockstep::Base">   (base_name optional)
//         <topic_qos>                        one per profile: writers and readers share it
//           <reliability> kind, max_blocking_time
//           <history> kind, depth
//           <durability> kind
//           <durability_service> history_kind, history_depth   (must mirror <history>)
//           <deadline> period    <lifespan> duration    <latency_budget> duration (0 only)
//           <liveliness> kind, lease_duration
//           <resource_limits> max_samples, max_instances, max_samples_per_instance
//           <representation><value><element>XCDR_DATA_REPRESENTATION</element></value>
//           <destination_order> kind (BY_RECEPTION_TIMESTAMP only)
// Durations are <sec>/<nanosec> (integers, DURATION_INFINITE_SEC/NSEC, DURATION_ZERO_SEC/NSEC);
// limits are integers or LENGTH_UNLIMITED; kinds are the DDS-XML enumerator names.
//
// Strictness (every error is a QosError naming the file, the profile, the policy and the line):
// malformed XML; unknown elements and attributes; bad values; a policy that neither vendor
// honours (time_based_filter, latency_budget != 0, ownership, partition, ...) or that one
// vendor refuses (destination_order BY_SOURCE_TIMESTAMP and presentation: not implemented by
// Fast DDS 2.9; all three resource limits finite with max_samples < max_instances *
// max_samples_per_instance: refused by Fast DDS 2.9); unknown or cyclic base_name; a leaf
// profile (one no other profile names as its base) that leaves out reliability, history,
// durability, deadline, lifespan, liveliness, resource_limits or representation; TRANSIENT_LOCAL
// with KEEP_ALL (QosProfile cannot say which durability_service history the vendors should use).
//
// Profiles are named "library::profile". durability_service_depth is always the history depth
// (Cyclone 0.10 serves late joiners from durability_service, Fast DDS from history).
#pragma once
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/transport/qos.hpp"
#include "tandem/transport/transport.hpp"

namespace tandem::transport {

enum class QosErrorKind {
  FileUnreadable,
  MalformedXml,
  UnknownElement,
  UnknownAttribute,
  BadValue,
  MissingPolicy,
  UnknownBase,
  BaseCycle,
  UnsupportedPolicy,  // neither vendor honours it, or tandem's QosProfile does not carry it
  VendorRefusal,      // one of the vendors refuses it
  Inconsistent,       // policies contradict each other (qos_inconsistency)
  DuplicateProfile,
  MissingProfile,
};
const char* to_string(QosErrorKind k);

class QosError : public TransportError {
 public:
  QosError(QosErrorKind kind, std::string file, int line, std::string profile, std::string policy,
           const std::string& message);
  QosErrorKind kind() const { return kind_; }
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 0 when unknown
  const std::string& profile() const { return profile_; }
  const std::string& policy() const { return policy_; }

 private:
  QosErrorKind kind_;
  std::string file_;
  int line_;
  std::string profile_;
  std::string policy_;
};

/// The resolved profiles of one file.
class QosProfiles {
 public:
  /// Where the profiles came from: a path, or "<embedded qos/profiles.xml>".
  const std::string& source() const { return source_; }
  /// The profile "library::profile"; throws QosError(MissingProfile) naming the file.
  const QosProfile& at(std::string_view qualified_name) const;
  const QosProfile* find(std::string_view qualified_name) const;
  /// Every profile, in file order.
  const std::vector<QosProfile>& all() const { return profiles_; }
  /// Leaf profiles only (profiles that no other profile uses as its base): the ones topics use.
  std::vector<std::string> leaf_names() const;
  /// For a base profile that leaves a required policy to its derived profiles: that policy.
  /// Nullopt for complete profiles (every leaf is complete, or the file was refused).
  std::optional<std::string> missing_policy(std::string_view qualified_name) const;

 private:
  friend QosProfiles parse_qos_xml(std::string_view xml, const std::string& source);
  std::string source_;
  std::vector<QosProfile> profiles_;
  std::vector<bool> leaf_;
  std::vector<std::string> incomplete_;
};

/// Parses profile XML text; `source` names it in errors.
QosProfiles parse_qos_xml(std::string_view xml, const std::string& source);
/// Reads and parses a file.
QosProfiles load_qos_file(const std::string& path);
/// The copy of qos/profiles.xml embedded into the library at build time (parsed once).
const QosProfiles& default_qos_profiles();
/// The embedded XML text itself.
std::string_view embedded_qos_xml();
/// `path` if given, else the embedded default.
QosProfiles load_qos_or_default(const std::optional<std::string>& path);

}  // namespace tandem::transport
