#include "security_plan.hpp"

#include <algorithm>
#include <set>

#include "tandem/common/json_reader.hpp"
#include "tandem/runtime/component.hpp"
#include "tandem/transport/vendor.hpp"

namespace tandem::app {

using config::ConfigError;
using security::HandshakeHalf;
using security::IdentitySpec;
using transport::Vendor;

namespace {

const char* const kRoles[] = {"@member", "@run_owner", "@obstacle_source"};

bool is_role(const std::string& w) { return std::find(std::begin(kRoles), std::end(kRoles), w) != std::end(kRoles); }

/// Topics whose writers include any of `who` (kinds and roles).
std::vector<std::string> topics_written_by(const transport::TopicTable& topics, const std::set<std::string>& who) {
  std::vector<std::string> out;
  for (const auto& t : topics.topics()) {
    if (!t.writers)
      throw ConfigError(topics.source() + ": topic '" + t.name +
                        "' has no 'writers': a secured run cannot say who may publish it");
    for (const auto& w : *t.writers) {
      if (!is_role(w) && !(w[0] != '@' && runtime::ComponentRegistry::instance().has(w)))
        throw ConfigError(topics.source() + ": topic '" + t.name + "': writer '" + w +
                          "' is neither a component kind of this build nor a role (@member, @run_owner, @obstacle_source)");
      if (who.count(w)) {
        out.push_back(t.name);
        break;
      }
    }
  }
  return out;
}

HandshakeHalf half_of(Vendor v) {
  return transport::vendor_capabilities(v).must_initiate_mixed_secure_handshakes ? HandshakeHalf::Lower
                                                                               : HandshakeHalf::Upper;
}

void check_dds_vendor(Vendor v, const std::string& where) {
  if (v == Vendor::Local)
    throw ConfigError(where + ": the local transport has no network to secure; --secure needs fastdds or cyclonedds");
}

// Readers of a topic partitioned by key read every partition and the default one (TopicInfo::
// reader_partitions); an identity that reads every topic may subscribe there. "*" alone grants
// the default partition only.
void add_partitioned_subscribes(IdentitySpec& id, const transport::TopicTable& topics) {
  for (const auto& t : topics.topics())
    if (!t.partition_by_key.empty()) id.partition_rules.push_back({t.name, {}, t.reader_partitions()});
}

IdentitySpec recorder_grant(const transport::TopicTable& topics) {
  IdentitySpec id{"tandem-recorder", "tandem-recorder", HandshakeHalf::Any, {}, {"*"}, {}};
  add_partitioned_subscribes(id, topics);
  return id;
}

IdentitySpec source_grant(const std::string& name, const transport::TopicTable& topics) {
  return {name, name, HandshakeHalf::Any, topics_written_by(topics, {"@obstacle_source"}),
          {"tandem/run_config", "tandem/progress"}, {}};
}

std::vector<IdentitySpec> both_halves(IdentitySpec id) {
  IdentitySpec lower = id, upper = id;
  lower.half = HandshakeHalf::Lower;
  upper.half = HandshakeHalf::Upper;
  lower.name += ".lower";
  upper.name += ".upper";
  return {lower, upper};
}

}  // namespace

std::string identity_name(const std::string& base, Vendor vendor) {
  return base + "." + security::to_string(half_of(vendor));
}

IdentitySpec process_grant(const Deployment& d, const ProcessSpec& process, const transport::TopicTable& topics) {
  std::set<std::string> who = {"@member"};
  for (const auto& c : process.components) who.insert(d.component(c).kind);
  if (&d.run_owner() == &process) who.insert("@run_owner");
  const std::string base = "tandem-" + process.name;
  IdentitySpec id{base, base, HandshakeHalf::Any, topics_written_by(topics, who), {"*"}, {}};
  add_partitioned_subscribes(id, topics);
  // A topic partitioned by key: the process publishes only in the partitions of the keys its
  // writers of it own (a helicopter's settings.vehicle_id), never in the default partition.
  for (auto& rule : id.partition_rules) {
    const auto at = std::find(id.publish.begin(), id.publish.end(), rule.topic);
    if (at == id.publish.end()) continue;
    id.publish.erase(at);
    const transport::TopicInfo& t = topics.at(rule.topic);
    for (const auto& c : process.components) {
      const ComponentSpec& spec = d.component(c);
      if (std::find(t.writers->begin(), t.writers->end(), spec.kind) == t.writers->end()) continue;
      const auto key = spec.settings.find(t.key.front());
      if (key == spec.settings.end() || !key->is_number_unsigned())
        throw ConfigError(d.file + ": component " + spec.name + " writes " + t.name +
                          ", which is partitioned by key: its settings need " + t.key.front());
      for (const auto& p : t.writer_partitions(key->get<uint32_t>())) rule.publish.push_back(p);
    }
  }
  return id;
}

security::PkiSpec security_plan(const Deployment& d, const transport::TopicTable& topics,
                                const std::vector<std::string>& obstacle_sources) {
  security::PkiSpec spec;
  spec.governance = {{kGovernance, "ENCRYPT", "ENCRYPT", "ENCRYPT", "ENCRYPT"}};
  std::vector<IdentitySpec> ids;
  for (const auto& p : d.processes) ids.push_back(process_grant(d, p, topics));
  ids.push_back(recorder_grant(topics));
  for (const auto& s : obstacle_sources) {
    if (s.empty() || s.find_first_of("/ ,=") != std::string::npos || s.rfind("tandem-", 0) == 0)
      throw ConfigError("--obstacle-source '" + s + "': expected a plain name (no '/', ' ', ',', '=', no 'tandem-' prefix)");
    ids.push_back(source_grant(s, topics));
  }
  for (auto& id : ids)
    for (auto& h : both_halves(id)) spec.identities.push_back(std::move(h));
  return spec;
}

security::IdentityFiles process_security(const std::string& dir, const Deployment& d, const ProcessSpec& process,
                                         Vendor vendor) {
  check_dds_vendor(vendor, d.file + ": process " + process.name);
  const IdentitySpec want = process_grant(d, process, transport::default_topic_table());
  return security::check_identity(dir, identity_name(want.name, vendor), kGovernance, &want);
}

security::IdentityFiles tool_security(const std::string& dir, const std::string& base, Vendor vendor) {
  check_dds_vendor(vendor, "identity " + base);
  return security::check_identity(dir, identity_name(base, vendor), kGovernance);
}

security::IdentityFiles source_security(const std::string& dir, const std::string& name, Vendor vendor) {
  check_dds_vendor(vendor, "identity " + name);
  const IdentitySpec want = source_grant(name, transport::default_topic_table());
  return security::check_identity(dir, identity_name(name, vendor), kGovernance, &want);
}

security::IdentityFiles recorder_security(const std::string& dir, Vendor vendor) {
  check_dds_vendor(vendor, "identity tandem-recorder");
  const IdentitySpec want = recorder_grant(transport::default_topic_table());
  return security::check_identity(dir, identity_name(want.name, vendor), kGovernance, &want);
}

}  // namespace tandem::app
