// Which DDS Security identities a deployment needs and what each may publish, from the topic
// table's `writers` (idl/topics.json) and the deployment's processes; and which identity files a
// process uses on its vendor. The PKI itself is made and checked by components/security, which
// knows nothing of deployments or vendors.
//
// Identities (one participant each; the participant's name "tandem-<process>" is the CN):
//   tandem-<process>.<half>   one per deployment process and handshake half (lower: Cyclone,
//                             upper: Fast DDS; see transport::VendorCapabilities)
//   tandem-recorder.<half>    reads every topic, writes none
//   <source>.<half>           an external obstacle source (--obstacle-source): writes obstacle
//                             tracks, reads RunConfig and Progress
// Every process identity subscribes to every topic: reading is confined to the roster by
// authentication; what the permissions restrict is who writes. A topic partitioned by key
// (idl/topics.json partition_by_key: tandem/vehicle_state) is granted per partition: a process
// publishes it only in the partitions of its own keys (helicopter i: "vehicle-<i>"), and reads
// it in every partition and the default one.
#pragma once
#include <string>
#include <vector>

#include "deployment.hpp"
#include "tandem/security/pki.hpp"
#include "tandem/transport/topics.hpp"

namespace tandem::app {

/// The one governance variant: authentication, access control, discovery, liveliness,
/// submessages and payloads encrypted, on either vendor and mixed. Mixed-vendor runs need no other
/// governance, only identities in the right handshake half (identity_name); a SIGN payload
/// variant was measured not to deliver between the vendors (docs/known-limitations.md).
inline constexpr const char* kGovernance = "encrypt";

/// The identity file stem of `base` ("tandem-heli1") on `vendor`: base + ".lower" or ".upper".
std::string identity_name(const std::string& base, transport::Vendor vendor);

/// What `process` of `d` may publish and subscribe (the half is left Any). Throws ConfigError
/// naming the topic table for a topic without `writers` or a writer that is no known kind/role.
security::IdentitySpec process_grant(const Deployment& d, const ProcessSpec& process, const transport::TopicTable& topics);

/// Every identity of the deployment (both halves), plus the recorder and the external sources.
security::PkiSpec security_plan(const Deployment& d, const transport::TopicTable& topics,
                                const std::vector<std::string>& obstacle_sources);

/// The checked files `process` uses on `vendor`: its certificate, key and signed permissions
/// must match what the deployment needs (security::check_identity).
security::IdentityFiles process_security(const std::string& dir, const Deployment& d, const ProcessSpec& process,
                                         transport::Vendor vendor);

/// The checked files of external obstacle source `name` (`tandem security init --obstacle-source
/// NAME`) on `vendor`: its permissions must be a source's (write obstacle tracks, read RunConfig
/// and Progress), or the error names the permissions file and the first rule that differs.
security::IdentityFiles source_security(const std::string& dir, const std::string& name, transport::Vendor vendor);

/// The checked files of the recorder identity (tandem-recorder: reads everything, writes nothing).
security::IdentityFiles recorder_security(const std::string& dir, transport::Vendor vendor);

/// The checked files of a non-process identity (recorder, external source) on `vendor`.
security::IdentityFiles tool_security(const std::string& dir, const std::string& base, transport::Vendor vendor);

}  // namespace tandem::app
