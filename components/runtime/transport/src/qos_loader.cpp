// QoS profiles: resolving the profiles of one file (base_name chains, completeness, the
// consistency and vendor rules of qos_loader.hpp) and loading the file or the embedded default.
// The XML reader itself is qos_xml.cpp.
#include "tandem/transport/qos_loader.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include "embedded_resources.hpp"
#include "file_text.hpp"
#include "qos_xml.hpp"
#include "tandem/transport/qos_rules.hpp"

namespace tandem::transport {

const char* to_string(QosErrorKind k) {
  switch (k) {
    case QosErrorKind::FileUnreadable: return "file unreadable";
    case QosErrorKind::MalformedXml: return "malformed XML";
    case QosErrorKind::UnknownElement: return "unknown element";
    case QosErrorKind::UnknownAttribute: return "unknown attribute";
    case QosErrorKind::BadValue: return "bad value";
    case QosErrorKind::MissingPolicy: return "missing policy";
    case QosErrorKind::UnknownBase: return "unknown base_name";
    case QosErrorKind::BaseCycle: return "base_name cycle";
    case QosErrorKind::UnsupportedPolicy: return "unsupported policy";
    case QosErrorKind::VendorRefusal: return "refused by a vendor";
    case QosErrorKind::Inconsistent: return "inconsistent policies";
    case QosErrorKind::DuplicateProfile: return "duplicate profile";
    case QosErrorKind::MissingProfile: return "missing profile";
  }
  return "?";
}

namespace {
std::string compose(QosErrorKind kind, const std::string& file, int line, const std::string& profile,
                    const std::string& policy, const std::string& message) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!profile.empty()) s += "profile '" + profile + "': ";
  if (!policy.empty()) s += "policy '" + policy + "': ";
  s += message + " [" + to_string(kind) + "]";
  return s;
}
}  // namespace

QosError::QosError(QosErrorKind kind, std::string file, int line, std::string profile, std::string policy,
                   const std::string& message)
    : TransportError(compose(kind, file, line, profile, policy, message)),
      kind_(kind),
      file_(std::move(file)),
      line_(line),
      profile_(std::move(profile)),
      policy_(std::move(policy)) {}

namespace {

using qos_xml::Partial;
using qos_xml::Setting;

template <class T, class U>
void overlay(const Setting<T>& s, U& field) {
  if (s.value) field = *s.value;
}

// The profiles of one file by name, and which of them are some profile's base.
struct ProfileIndex {
  std::map<std::string, std::size_t> by_name;
  std::vector<bool> is_base;
};

ProfileIndex index_profiles(const std::vector<Partial>& partials, const std::string& source) {
  ProfileIndex ix;
  for (std::size_t i = 0; i < partials.size(); ++i) ix.by_name[partials[i].name] = i;
  ix.is_base.assign(partials.size(), false);
  for (const Partial& p : partials) {
    if (p.base.empty()) continue;
    auto it = ix.by_name.find(p.base);
    if (it == ix.by_name.end()) {
      throw QosError(QosErrorKind::UnknownBase, source, p.base_line, p.name, "base_name",
                     "base_name '" + p.base + "' names no profile in this file");
    }
    ix.is_base[it->second] = true;
  }
  return ix;
}

// Profile i's chain of bases, root first; a repeated name is a cycle.
std::vector<std::size_t> base_chain(const std::vector<Partial>& partials, const ProfileIndex& ix, std::size_t i,
                                    const std::string& source) {
  std::vector<std::size_t> chain;
  std::set<std::size_t> seen;
  for (std::size_t j = i;;) {
    if (!seen.insert(j).second) {
      std::string path;
      for (std::size_t k : chain) path += partials[k].name + " -> ";
      throw QosError(QosErrorKind::BaseCycle, source, partials[i].base_line, partials[i].name, "base_name",
                     "base_name cycle: " + path + partials[j].name);
    }
    chain.push_back(j);
    if (partials[j].base.empty()) break;
    j = ix.by_name.at(partials[j].base);
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

// A profile with its chain applied, and what the checks need to know about how it was written.
struct Resolved {
  QosProfile q;
  std::set<std::string> policies;  // every policy element of the chain
  Setting<HistoryKind> ds_kind;    // durability_service as written (last in the chain wins)
  Setting<int32_t> ds_depth;
};

Resolved apply_chain(const std::vector<Partial>& partials, const std::vector<std::size_t>& chain, std::size_t i) {
  Resolved r;
  QosProfile& q = r.q;
  q.name = partials[i].name;
  for (std::size_t k : chain) {
    const Partial& p = partials[k];
    overlay(p.reliability, q.reliability);
    overlay(p.max_blocking_time_ns, q.max_blocking_time_ns);
    overlay(p.history, q.history);
    overlay(p.history_depth, q.history_depth);
    overlay(p.durability, q.durability);
    overlay(p.deadline_ns, q.deadline_ns);
    overlay(p.lifespan_ns, q.lifespan_ns);
    overlay(p.liveliness, q.liveliness);
    overlay(p.liveliness_lease_ns, q.liveliness_lease_ns);
    overlay(p.max_samples, q.max_samples);
    overlay(p.max_instances, q.max_instances);
    overlay(p.max_samples_per_instance, q.max_samples_per_instance);
    overlay(p.representation, q.representation);
    if (p.ds_history_depth.value) r.ds_depth = p.ds_history_depth;
    if (p.ds_history_kind.value) r.ds_kind = p.ds_history_kind;
    r.policies.insert(p.policies.begin(), p.policies.end());
  }
  q.durability_service_depth = q.history_depth;
  return r;
}

// The first policy (and why) that a profile, with its bases, leaves to a vendor default. A
// profile that topics use states every policy whose writer/reader defaults differ between the
// vendors, so nothing depends on a vendor default.
std::optional<std::pair<std::string, std::string>> first_missing(const std::vector<Partial>& partials,
                                                                 const std::vector<std::size_t>& chain,
                                                                 const std::set<std::string>& policies) {
  for (const char* required : {"reliability", "history", "durability", "deadline", "lifespan", "liveliness",
                               "resource_limits", "representation"}) {
    if (!policies.count(required)) {
      return std::make_pair(std::string(required), std::string("the profile (with its bases) does not state <") +
                                                       required + ">; every profile used by topics states it explicitly");
    }
  }
  const auto stated = [&](auto member) {
    return std::any_of(chain.begin(), chain.end(), [&](std::size_t k) { return (partials[k].*member).value.has_value(); });
  };
  if (!stated(&Partial::max_samples) || !stated(&Partial::max_instances) || !stated(&Partial::max_samples_per_instance)) {
    return std::make_pair(std::string("resource_limits"),
                          std::string("state max_samples, max_instances and max_samples_per_instance explicitly (Fast "
                                      "DDS defaults to 5000/10/400, Cyclone to unlimited)"));
  }
  if (!stated(&Partial::reliability)) return std::make_pair(std::string("reliability.kind"), std::string("reliability needs a <kind>"));
  if (!stated(&Partial::history)) return std::make_pair(std::string("history.kind"), std::string("history needs a <kind>"));
  if (!stated(&Partial::liveliness)) return std::make_pair(std::string("liveliness.kind"), std::string("liveliness needs a <kind>"));
  return std::nullopt;
}

// The rules between policies, on the resolved profile; `line` is where errors point by default.
void check_resolved(const Resolved& r, const std::string& source, int line) {
  const QosProfile& q = r.q;
  auto fail = [&](QosErrorKind kind, const std::string& policy, const std::string& msg, int at = 0) {
    throw QosError(kind, source, at ? at : line, q.name, policy, msg);
  };
  // durability_service mirrors history (Cyclone serves late joiners from it).
  if (r.ds_kind.value && *r.ds_kind.value != q.history) {
    fail(QosErrorKind::Inconsistent, "durability_service.history_kind",
         std::string("must mirror history.kind (") + to_string(q.history) + ")", r.ds_kind.line);
  }
  if (r.ds_depth.value && *r.ds_depth.value != q.history_depth) {
    fail(QosErrorKind::Inconsistent, "durability_service.history_depth",
         "must mirror history.depth (" + std::to_string(q.history_depth) + "), got " + std::to_string(*r.ds_depth.value),
         r.ds_depth.line);
  }
  if (q.durability == Durability::TransientLocal && q.history == HistoryKind::KeepAll) {
    fail(QosErrorKind::UnsupportedPolicy, "durability",
         "TRANSIENT_LOCAL with KEEP_ALL is not supported: QosProfile cannot say which durability_service history "
         "the vendors should serve late joiners; use KEEP_LAST with the depth they need");
  }
  if (auto why = qos_inconsistency(q)) {
    const std::string policy = why->substr(0, why->find(':'));
    fail(QosErrorKind::Inconsistent, policy, *why);
  }
  if (q.max_samples != kUnlimited && q.max_instances != kUnlimited && q.max_samples_per_instance != kUnlimited &&
      static_cast<int64_t>(q.max_samples) <
          static_cast<int64_t>(q.max_instances) * static_cast<int64_t>(q.max_samples_per_instance)) {
    fail(QosErrorKind::VendorRefusal, "resource_limits.max_samples",
         "Fast DDS 2.9 (fastdds) refuses max_samples " + std::to_string(q.max_samples) +
             " < max_instances * max_samples_per_instance = " +
             std::to_string(static_cast<int64_t>(q.max_instances) * q.max_samples_per_instance));
  }
}

}  // namespace

QosProfiles parse_qos_xml(std::string_view xml, const std::string& source) {
  const std::vector<Partial> partials = qos_xml::parse_profiles(xml, source);
  const ProfileIndex ix = index_profiles(partials, source);
  QosProfiles out;
  out.source_ = source;
  for (std::size_t i = 0; i < partials.size(); ++i) {
    const std::vector<std::size_t> chain = base_chain(partials, ix, i, source);
    const Resolved r = apply_chain(partials, chain, i);
    // Leaves must be complete; a base may leave policies to the profiles that derive from it.
    const auto missing = first_missing(partials, chain, r.policies);
    if (missing && !ix.is_base[i])
      throw QosError(QosErrorKind::MissingPolicy, source, partials[i].line, r.q.name, missing->first, missing->second);
    check_resolved(r, source, partials[i].line);
    out.profiles_.push_back(r.q);
    out.leaf_.push_back(!ix.is_base[i]);
    out.incomplete_.push_back(missing ? missing->first : std::string());
  }
  return out;
}

const QosProfile* QosProfiles::find(std::string_view name) const {
  for (const auto& p : profiles_)
    if (p.name == name) return &p;
  return nullptr;
}

const QosProfile& QosProfiles::at(std::string_view name) const {
  if (const QosProfile* p = find(name)) return *p;
  std::string known;
  for (const auto& p : profiles_) known += (known.empty() ? "" : ", ") + p.name;
  throw QosError(QosErrorKind::MissingProfile, source_, 0, std::string(name), "",
                 "no such profile (the file has: " + known + ")");
}

std::optional<std::string> QosProfiles::missing_policy(std::string_view name) const {
  for (std::size_t i = 0; i < profiles_.size(); ++i) {
    if (profiles_[i].name == name) {
      if (incomplete_[i].empty()) return std::nullopt;
      return incomplete_[i];
    }
  }
  return std::nullopt;
}

std::vector<std::string> QosProfiles::leaf_names() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < profiles_.size(); ++i)
    if (leaf_[i]) out.push_back(profiles_[i].name);
  return out;
}

QosProfiles load_qos_file(const std::string& path) {
  const auto text = detail::read_file_text(path);
  if (!text) throw QosError(QosErrorKind::FileUnreadable, path, 0, "", "", "cannot open the QoS profile file");
  return parse_qos_xml(*text, path);
}

std::string_view embedded_qos_xml() { return std::string_view(embedded::kQosProfilesXml, embedded::kQosProfilesXmlSize); }

const QosProfiles& default_qos_profiles() {
  static const QosProfiles profiles = parse_qos_xml(embedded_qos_xml(), "<embedded qos/profiles.xml>");
  return profiles;
}

QosProfiles load_qos_or_default(const std::optional<std::string>& path) {
  return path ? load_qos_file(*path) : default_qos_profiles();
}

}  // namespace tandem::transport
