// The strict DDS-XML subset reader (see qos_loader.hpp for the accepted grammar).
#include "tandem/transport/qos_loader.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "embedded_resources.hpp"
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

using tinyxml2::XMLElement;

// Policies that exist in DDS-XML but that tandem refuses, and why. The reasons come from
// dds-runtime.md B.2.1 and B.3.3.
struct Refused {
  const char* element;
  QosErrorKind kind;
  const char* why;
};
constexpr Refused kRefused[] = {
    {"time_based_filter", QosErrorKind::UnsupportedPolicy,
     "neither vendor honours it (Fast DDS 2.9: not implemented; Cyclone 0.10: accepted but not enforced); "
     "decimate on the writer side instead"},
    {"presentation", QosErrorKind::VendorRefusal, "not implemented by Fast DDS 2.9 (fastdds)"},
    {"ownership", QosErrorKind::UnsupportedPolicy, "not carried by tandem's QosProfile (both vendors would map it)"},
    {"ownership_strength", QosErrorKind::UnsupportedPolicy, "not carried by tandem's QosProfile"},
    {"partition", QosErrorKind::UnsupportedPolicy,
     "a publisher/subscriber policy, not part of a topic_qos profile"},
    {"transport_priority", QosErrorKind::UnsupportedPolicy,
     "neither vendor honours it (Fast DDS 2.9: 'will be implemented'); keep the default"},
    {"writer_data_lifecycle", QosErrorKind::UnsupportedPolicy, "not carried by tandem's QosProfile; keep the default"},
    {"reader_data_lifecycle", QosErrorKind::UnsupportedPolicy, "not carried by tandem's QosProfile; keep the default"},
    {"user_data", QosErrorKind::UnsupportedPolicy, "not carried by tandem's QosProfile"},
    {"topic_data", QosErrorKind::UnsupportedPolicy, "not carried by tandem's QosProfile"},
    {"group_data", QosErrorKind::UnsupportedPolicy, "not carried by tandem's QosProfile"},
    {"entity_factory", QosErrorKind::UnsupportedPolicy, "not carried by tandem's QosProfile"},
    {"type_consistency", QosErrorKind::UnsupportedPolicy,
     "types are matched by name only (no TypeObject, dds-runtime.md A.2.6)"},
    {"property", QosErrorKind::UnsupportedPolicy, "vendor properties belong in qos/vendor/"},
};

// A profile as written: each field set only if some element gave it, with its line.
template <class T>
struct Setting {
  std::optional<T> value;
  int line = 0;
};

struct Partial {
  std::string name;  // qualified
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

class Parser {
 public:
  Parser(std::string source) : file_(std::move(source)) {}

  QosError error(QosErrorKind kind, const XMLElement* at, const std::string& profile, const std::string& policy,
                 const std::string& msg) const {
    return QosError(kind, file_, at ? at->GetLineNum() : 0, profile, policy, msg);
  }

  void only_attributes(const XMLElement* e, std::initializer_list<const char*> allowed, const std::string& profile,
                       const std::string& policy) const {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string n = a->Name();
      bool ok = false;
      for (const char* x : allowed) ok = ok || n == x;
      if (!ok) {
        throw error(QosErrorKind::UnknownAttribute, e, profile, policy,
                    "attribute '" + n + "' is not allowed on <" + e->Name() + ">");
      }
    }
  }

  // The trimmed text of a leaf element; child elements are an error.
  std::string text(const XMLElement* e, const std::string& profile, const std::string& policy) const {
    only_attributes(e, {}, profile, policy);
    if (const XMLElement* c = e->FirstChildElement()) {
      throw error(QosErrorKind::UnknownElement, c, profile, policy,
                  "element <" + std::string(c->Name()) + "> is not allowed inside <" + e->Name() + ">");
    }
    std::string t = e->GetText() ? e->GetText() : "";
    const auto b = t.find_first_not_of(" \t\r\n");
    const auto en = t.find_last_not_of(" \t\r\n");
    return b == std::string::npos ? std::string() : t.substr(b, en - b + 1);
  }

  // Calls `on(child)` for each child element whose name is in `allowed` (each at most once),
  // errors on any other child or on repeated ones.
  void children(const XMLElement* e, std::initializer_list<const char*> allowed, const std::string& profile,
                const std::string& policy, const std::function<void(const XMLElement*, const std::string&)>& on) const {
    std::set<std::string> seen;
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string n = c->Name();
      bool ok = false;
      for (const char* x : allowed) ok = ok || n == x;
      const std::string where = policy.empty() ? n : policy + "." + n;
      if (!ok) {
        std::string allowed_list;
        for (const char* x : allowed) allowed_list += (allowed_list.empty() ? "" : ", ") + std::string(x);
        throw error(QosErrorKind::UnknownElement, c, profile, where,
                    "unknown element <" + n + "> inside <" + e->Name() + "> (allowed: " + allowed_list + ")");
      }
      if (!seen.insert(n).second) {
        throw error(QosErrorKind::BadValue, c, profile, where, "element <" + n + "> appears twice");
      }
      on(c, where);
    }
  }

  int32_t parse_int(const XMLElement* e, const std::string& profile, const std::string& policy, bool allow_unlimited,
                    int32_t min) const {
    const std::string t = text(e, profile, policy);
    if (allow_unlimited && t == "LENGTH_UNLIMITED") return kUnlimited;
    std::size_t pos = 0;
    long long v = 0;
    bool ok = !t.empty() && (std::isdigit(static_cast<unsigned char>(t[0])) || t[0] == '-');
    if (ok) {
      try {
        v = std::stoll(t, &pos);
      } catch (...) {
        ok = false;
      }
    }
    if (!ok || pos != t.size() || v < min || v > INT32_MAX) {
      throw error(QosErrorKind::BadValue, e, profile, policy,
                  "expected an integer >= " + std::to_string(min) + (allow_unlimited ? " or LENGTH_UNLIMITED" : "") +
                      ", got '" + t + "'");
    }
    return static_cast<int32_t>(v);
  }

  // <sec>/<nanosec> -> ns, or kInfiniteNs.
  int64_t parse_duration(const XMLElement* e, const std::string& profile, const std::string& policy) const {
    only_attributes(e, {}, profile, policy);
    std::optional<std::string> sec, nsec;
    const XMLElement* sec_e = nullptr;
    const XMLElement* nsec_e = nullptr;
    children(e, {"sec", "nanosec"}, profile, policy, [&](const XMLElement* c, const std::string& where) {
      if (std::string(c->Name()) == "sec") {
        sec = text(c, profile, where);
        sec_e = c;
      } else {
        nsec = text(c, profile, where);
        nsec_e = c;
      }
    });
    if (!sec && !nsec) throw error(QosErrorKind::BadValue, e, profile, policy, "a duration needs <sec> and/or <nanosec>");
    const bool inf_s = sec && (*sec == "DURATION_INFINITE_SEC" || *sec == "DURATION_INFINITY");
    const bool inf_n = nsec && (*nsec == "DURATION_INFINITE_NSEC" || *nsec == "DURATION_INFINITY");
    if (inf_s || inf_n) {
      if ((sec && !inf_s) || (nsec && !inf_n)) {
        throw error(QosErrorKind::BadValue, e, profile, policy,
                    "an infinite duration needs DURATION_INFINITE_SEC and DURATION_INFINITE_NSEC together");
      }
      return kInfiniteNs;
    }
    auto number = [&](const std::optional<std::string>& t, const XMLElement* at, const char* zero, long long max,
                      const std::string& where) -> long long {
      if (!t) return 0;
      if (*t == zero) return 0;
      std::size_t pos = 0;
      long long v = -1;
      try {
        if (!t->empty() && std::isdigit(static_cast<unsigned char>((*t)[0]))) v = std::stoll(*t, &pos);
      } catch (...) {
        v = -1;
      }
      if (v < 0 || pos != t->size() || v > max) {
        throw error(QosErrorKind::BadValue, at, profile, where,
                    "expected an integer in [0, " + std::to_string(max) + "] or " + zero + ", got '" + *t + "'");
      }
      return v;
    };
    // 9'000'000'000 s keeps s * 1e9 + ns below INT64_MAX (the infinite marker).
    const long long s = number(sec, sec_e, "DURATION_ZERO_SEC", 9'000'000'000LL, policy + ".sec");
    const long long ns = number(nsec, nsec_e, "DURATION_ZERO_NSEC", 999'999'999LL, policy + ".nanosec");
    return s * 1'000'000'000LL + ns;
  }

  template <class E>
  E parse_kind(const XMLElement* e, const std::string& profile, const std::string& policy,
               std::initializer_list<std::pair<const char*, E>> accepted,
               std::initializer_list<std::pair<const char*, const char*>> refused) const {
    const std::string t = text(e, profile, policy);
    for (const auto& [name, v] : accepted)
      if (t == name) return v;
    for (const auto& [name, why] : refused)
      if (t == name) throw error(QosErrorKind::UnsupportedPolicy, e, profile, policy, t + " is not supported: " + why);
    std::string list;
    for (const auto& [name, v] : accepted) list += (list.empty() ? "" : ", ") + std::string(name);
    throw error(QosErrorKind::BadValue, e, profile, policy, "unknown kind '" + t + "' (expected " + list + ")");
  }

  template <class T>
  static void set(Setting<T>& s, T v, const XMLElement* e) {
    s.value = v;
    s.line = e->GetLineNum();
  }

  void parse_topic_qos(const XMLElement* tq, Partial& p) const {
    const std::string& prof = p.name;
    only_attributes(tq, {}, prof, "");
    std::set<std::string> seen;
    for (const XMLElement* pe = tq->FirstChildElement(); pe; pe = pe->NextSiblingElement()) {
      const std::string pol = pe->Name();
      for (const Refused& r : kRefused) {
        if (pol == r.element) throw error(r.kind, pe, prof, pol, std::string("<") + pol + "> is not supported: " + r.why);
      }
      if (!seen.insert(pol).second) throw error(QosErrorKind::BadValue, pe, prof, pol, "policy given twice");
      only_attributes(pe, {}, prof, pol);
      p.policies.insert(pol);
      if (pol == "reliability") {
        children(pe, {"kind", "max_blocking_time"}, prof, pol, [&](const XMLElement* c, const std::string& w) {
          if (std::string(c->Name()) == "kind") {
            set(p.reliability,
                parse_kind<Reliability>(c, prof, w,
                                        {{"RELIABLE_RELIABILITY_QOS", Reliability::Reliable},
                                         {"BEST_EFFORT_RELIABILITY_QOS", Reliability::BestEffort}},
                                        {}),
                c);
          } else {
            set(p.max_blocking_time_ns, parse_duration(c, prof, w), c);
          }
        });
      } else if (pol == "history") {
        children(pe, {"kind", "depth"}, prof, pol, [&](const XMLElement* c, const std::string& w) {
          if (std::string(c->Name()) == "kind") {
            set(p.history,
                parse_kind<HistoryKind>(
                    c, prof, w, {{"KEEP_LAST_HISTORY_QOS", HistoryKind::KeepLast}, {"KEEP_ALL_HISTORY_QOS", HistoryKind::KeepAll}},
                    {}),
                c);
          } else {
            set(p.history_depth, parse_int(c, prof, w, false, 1), c);
          }
        });
      } else if (pol == "durability") {
        children(pe, {"kind"}, prof, pol, [&](const XMLElement* c, const std::string& w) {
          set(p.durability,
              parse_kind<Durability>(
                  c, prof, w,
                  {{"VOLATILE_DURABILITY_QOS", Durability::Volatile},
                   {"TRANSIENT_LOCAL_DURABILITY_QOS", Durability::TransientLocal}},
                  {{"TRANSIENT_DURABILITY_QOS", "needs a durability service (Cyclone 0.10 has none; Fast DDS 2.9 needs "
                                                "its persistence plugin)"},
                   {"PERSISTENT_DURABILITY_QOS", "needs a durability service (Cyclone 0.10 has none; Fast DDS 2.9 needs "
                                                 "its persistence plugin)"}}),
              c);
        });
      } else if (pol == "durability_service") {
        children(pe, {"history_kind", "history_depth", "service_cleanup_delay", "max_samples", "max_instances",
                      "max_samples_per_instance"},
                 prof, pol, [&](const XMLElement* c, const std::string& w) {
                   const std::string n = c->Name();
                   if (n == "history_kind") {
                     set(p.ds_history_kind,
                         parse_kind<HistoryKind>(c, prof, w,
                                                 {{"KEEP_LAST_HISTORY_QOS", HistoryKind::KeepLast},
                                                  {"KEEP_ALL_HISTORY_QOS", HistoryKind::KeepAll}},
                                                 {}),
                         c);
                   } else if (n == "history_depth") {
                     set(p.ds_history_depth, parse_int(c, prof, w, false, 1), c);
                   } else {
                     throw error(QosErrorKind::UnsupportedPolicy, c, prof, w,
                                 "<" + n + "> is not carried by tandem's QosProfile (the mapping mirrors history and "
                                           "resource_limits into durability_service)");
                   }
                 });
      } else if (pol == "deadline") {
        children(pe, {"period"}, prof, pol,
                 [&](const XMLElement* c, const std::string& w) { set(p.deadline_ns, parse_duration(c, prof, w), c); });
      } else if (pol == "lifespan") {
        children(pe, {"duration"}, prof, pol,
                 [&](const XMLElement* c, const std::string& w) { set(p.lifespan_ns, parse_duration(c, prof, w), c); });
      } else if (pol == "latency_budget") {
        children(pe, {"duration"}, prof, pol, [&](const XMLElement* c, const std::string& w) {
          if (parse_duration(c, prof, w) != 0) {
            throw error(QosErrorKind::UnsupportedPolicy, c, prof, w,
                        "a non-zero latency_budget is not supported: Fast DDS 2.9 ignores it and Cyclone 0.10 switches "
                        "to its asynchronous write path (dds-runtime.md B.2.1)");
          }
        });
      } else if (pol == "liveliness") {
        children(pe, {"kind", "lease_duration"}, prof, pol, [&](const XMLElement* c, const std::string& w) {
          if (std::string(c->Name()) == "kind") {
            set(p.liveliness,
                parse_kind<LivelinessKind>(
                    c, prof, w,
                    {{"AUTOMATIC_LIVELINESS_QOS", LivelinessKind::Automatic},
                     {"MANUAL_BY_TOPIC_LIVELINESS_QOS", LivelinessKind::ManualByTopic}},
                    {{"MANUAL_BY_PARTICIPANT_LIVELINESS_QOS", "not carried by tandem's QosProfile"}}),
                c);
          } else {
            set(p.liveliness_lease_ns, parse_duration(c, prof, w), c);
          }
        });
      } else if (pol == "resource_limits") {
        children(pe, {"max_samples", "max_instances", "max_samples_per_instance"}, prof, pol,
                 [&](const XMLElement* c, const std::string& w) {
                   const std::string n = c->Name();
                   const int32_t v = parse_int(c, prof, w, true, 1);
                   if (n == "max_samples") set(p.max_samples, v, c);
                   if (n == "max_instances") set(p.max_instances, v, c);
                   if (n == "max_samples_per_instance") set(p.max_samples_per_instance, v, c);
                 });
      } else if (pol == "representation") {
        children(pe, {"value"}, prof, pol, [&](const XMLElement* v, const std::string& w) {
          only_attributes(v, {}, prof, w);
          int n = 0;
          children(v, {"element"}, prof, w, [&](const XMLElement* el, const std::string& w2) {
            ++n;
            set(p.representation,
                parse_kind<DataRepresentation>(
                    el, prof, w2, {{"XCDR_DATA_REPRESENTATION", DataRepresentation::Xcdr1}},
                    {{"XCDR2_DATA_REPRESENTATION",
                      "Fast DDS 2.9 is effectively XCDR1-only; XCDR2 breaks interop (dds-runtime.md A.2.6)"},
                     {"XML_DATA_REPRESENTATION", "neither vendor implements it"}}),
                el);
          });
          if (n == 0) throw error(QosErrorKind::BadValue, v, prof, w, "<value> needs one <element>");
        });
        if (!p.representation.value) {
          throw error(QosErrorKind::BadValue, pe, prof, pol, "<representation> needs <value><element>...</element></value>");
        }
      } else if (pol == "destination_order") {
        children(pe, {"kind"}, prof, pol, [&](const XMLElement* c, const std::string& w) {
          const std::string t = text(c, prof, w);
          if (t == "BY_SOURCE_TIMESTAMP_DESTINATIONORDER_QOS") {
            throw error(QosErrorKind::VendorRefusal, c, prof, w,
                        "BY_SOURCE_TIMESTAMP is not implemented by Fast DDS 2.9 (fastdds); profiles must hold on "
                        "every vendor");
          }
          if (t != "BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS") {
            throw error(QosErrorKind::BadValue, c, prof, w,
                        "unknown kind '" + t + "' (expected BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS)");
          }
        });
      } else {
        throw error(QosErrorKind::UnknownElement, pe, prof, pol,
                    "unknown policy <" + pol + "> in <topic_qos> (allowed: reliability, history, durability, "
                    "durability_service, deadline, lifespan, latency_budget, liveliness, resource_limits, "
                    "representation, destination_order)");
      }
    }
  }

  std::vector<Partial> parse_document(std::string_view xml) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
      throw QosError(QosErrorKind::MalformedXml, file_, doc.ErrorLineNum(), "", "",
                     std::string("malformed XML: ") + doc.ErrorStr());
    }
    const XMLElement* root = doc.RootElement();
    if (!root || std::string(root->Name()) != "dds") {
      throw QosError(QosErrorKind::UnknownElement, file_, root ? root->GetLineNum() : 0, "", "",
                     "the root element must be <dds>");
    }
    only_attributes(root, {"xmlns", "xmlns:xsi", "xsi:noNamespaceSchemaLocation", "xsi:schemaLocation"}, "", "");
    std::vector<Partial> out;
    std::set<std::string> libraries;
    for (const XMLElement* lib = root->FirstChildElement(); lib; lib = lib->NextSiblingElement()) {
      if (std::string(lib->Name()) != "qos_library") {
        throw error(QosErrorKind::UnknownElement, lib, "", "",
                    "unknown element <" + std::string(lib->Name()) + "> inside <dds> (allowed: qos_library)");
      }
      only_attributes(lib, {"name"}, "", "");
      const char* lib_name = lib->Attribute("name");
      if (!lib_name || !*lib_name) throw error(QosErrorKind::BadValue, lib, "", "", "<qos_library> needs a name");
      if (!libraries.insert(lib_name).second) {
        throw error(QosErrorKind::DuplicateProfile, lib, "", "", std::string("qos_library '") + lib_name + "' appears twice");
      }
      for (const XMLElement* pe = lib->FirstChildElement(); pe; pe = pe->NextSiblingElement()) {
        if (std::string(pe->Name()) != "qos_profile") {
          throw error(QosErrorKind::UnknownElement, pe, "", "",
                      "unknown element <" + std::string(pe->Name()) + "> inside <qos_library name=\"" + lib_name +
                          "\"> (allowed: qos_profile)");
        }
        const char* pname = pe->Attribute("name");
        const std::string qualified = std::string(lib_name) + "::" + (pname ? pname : "");
        only_attributes(pe, {"name", "base_name"}, qualified, "");
        if (!pname || !*pname) throw error(QosErrorKind::BadValue, pe, "", "", "<qos_profile> needs a name");
        if (std::string(pname).find(':') != std::string::npos) {
          throw error(QosErrorKind::BadValue, pe, qualified, "", "a profile name must not contain ':'");
        }
        Partial p;
        p.name = qualified;
        p.line = pe->GetLineNum();
        if (const char* base = pe->Attribute("base_name")) {
          const std::string b = base;
          p.base = b.find("::") == std::string::npos ? std::string(lib_name) + "::" + b : b;
          p.base_line = pe->GetLineNum();
          if (b.empty()) throw error(QosErrorKind::BadValue, pe, qualified, "", "base_name is empty");
        }
        for (const auto& q : out) {
          if (q.name == qualified) throw error(QosErrorKind::DuplicateProfile, pe, qualified, "", "profile defined twice");
        }
        int topic_qos = 0;
        for (const XMLElement* c = pe->FirstChildElement(); c; c = c->NextSiblingElement()) {
          const std::string n = c->Name();
          if (n == "topic_qos") {
            if (++topic_qos > 1) throw error(QosErrorKind::BadValue, c, qualified, "", "<topic_qos> appears twice");
            parse_topic_qos(c, p);
          } else if (n == "datawriter_qos" || n == "datareader_qos" || n == "participant_qos" ||
                     n == "publisher_qos" || n == "subscriber_qos" || n == "domainparticipant_qos") {
            throw error(QosErrorKind::UnknownElement, c, qualified, "",
                        "<" + n + "> is not part of tandem's subset: a profile has one <topic_qos> that writers and "
                                  "readers share");
          } else {
            throw error(QosErrorKind::UnknownElement, c, qualified, "",
                        "unknown element <" + n + "> inside <qos_profile> (allowed: topic_qos)");
          }
        }
        out.push_back(std::move(p));
      }
    }
    if (out.empty()) throw QosError(QosErrorKind::MissingProfile, file_, root->GetLineNum(), "", "", "the file defines no profile");
    return out;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// Overlays `p`'s settings on `base`.
template <class T, class U>
void overlay(const Setting<T>& s, U& field) {
  if (s.value) field = *s.value;
}

}  // namespace

QosProfiles parse_qos_xml(std::string_view xml, const std::string& source) {
  Parser parser(source);
  std::vector<Partial> partials = parser.parse_document(xml);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < partials.size(); ++i) index[partials[i].name] = i;

  std::vector<bool> is_base(partials.size(), false);
  for (const Partial& p : partials) {
    if (p.base.empty()) continue;
    auto it = index.find(p.base);
    if (it == index.end()) {
      throw QosError(QosErrorKind::UnknownBase, source, p.base_line, p.name, "base_name",
                     "base_name '" + p.base + "' names no profile in this file");
    }
    is_base[it->second] = true;
  }

  // Each profile's chain, root first; a repeated name is a cycle.
  auto chain_of = [&](std::size_t i) {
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
      j = index.at(partials[j].base);
    }
    std::reverse(chain.begin(), chain.end());
    return chain;
  };

  QosProfiles out;
  out.source_ = source;
  for (std::size_t i = 0; i < partials.size(); ++i) {
    const std::vector<std::size_t> chain = chain_of(i);
    QosProfile q;
    q.name = partials[i].name;
    std::set<std::string> policies;
    std::optional<int32_t> ds_depth;
    std::optional<HistoryKind> ds_kind;
    int ds_depth_line = 0, ds_kind_line = 0;
    int last_line = partials[i].line;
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
      if (p.ds_history_depth.value) {
        ds_depth = p.ds_history_depth.value;
        ds_depth_line = p.ds_history_depth.line;
      }
      if (p.ds_history_kind.value) {
        ds_kind = p.ds_history_kind.value;
        ds_kind_line = p.ds_history_kind.line;
      }
      policies.insert(p.policies.begin(), p.policies.end());
    }
    auto fail = [&](QosErrorKind kind, const std::string& policy, const std::string& msg, int line = 0) {
      throw QosError(kind, source, line ? line : last_line, q.name, policy, msg);
    };
    // A profile that topics use states every policy whose writer/reader defaults differ
    // between the vendors, so nothing depends on a vendor default. Leaves must be complete;
    // a base may leave policies to the profiles that derive from it.
    std::optional<std::pair<std::string, std::string>> missing;
    for (const char* required : {"reliability", "history", "durability", "deadline", "lifespan", "liveliness",
                                 "resource_limits", "representation"}) {
      if (!missing && !policies.count(required)) {
        missing.emplace(required, std::string("the profile (with its bases) does not state <") + required +
                                      ">; every profile used by topics states it explicitly");
      }
    }
    bool ms = false, mi = false, mspi = false, rk = false, hk = false, lk = false;
    for (std::size_t k : chain) {
      ms = ms || partials[k].max_samples.value.has_value();
      mi = mi || partials[k].max_instances.value.has_value();
      mspi = mspi || partials[k].max_samples_per_instance.value.has_value();
      rk = rk || partials[k].reliability.value.has_value();
      hk = hk || partials[k].history.value.has_value();
      lk = lk || partials[k].liveliness.value.has_value();
    }
    if (!missing && (!ms || !mi || !mspi)) {
      missing.emplace("resource_limits",
                      "state max_samples, max_instances and max_samples_per_instance explicitly (Fast DDS defaults "
                      "to 5000/10/400, Cyclone to unlimited)");
    }
    if (!missing && !rk) missing.emplace("reliability.kind", "reliability needs a <kind>");
    if (!missing && !hk) missing.emplace("history.kind", "history needs a <kind>");
    if (!missing && !lk) missing.emplace("liveliness.kind", "liveliness needs a <kind>");
    if (missing && !is_base[i]) fail(QosErrorKind::MissingPolicy, missing->first, missing->second);
    // durability_service mirrors history (Cyclone serves late joiners from it).
    if (ds_kind && *ds_kind != q.history) {
      fail(QosErrorKind::Inconsistent, "durability_service.history_kind",
           std::string("must mirror history.kind (") + to_string(q.history) + ")", ds_kind_line);
    }
    if (ds_depth && *ds_depth != q.history_depth) {
      fail(QosErrorKind::Inconsistent, "durability_service.history_depth",
           "must mirror history.depth (" + std::to_string(q.history_depth) + "), got " + std::to_string(*ds_depth),
           ds_depth_line);
    }
    q.durability_service_depth = q.history_depth;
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
    out.profiles_.push_back(q);
    out.leaf_.push_back(!is_base[i]);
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw QosError(QosErrorKind::FileUnreadable, path, 0, "", "", "cannot open the QoS profile file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_qos_xml(ss.str(), path);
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
