// The strict DDS-XML subset reader (qos_loader.hpp lists the accepted grammar): one Parser per
// document, one member per policy of <topic_qos>.
#include "qos_xml.hpp"

#include <tinyxml2.h>

#include <cctype>
#include <functional>
#include <initializer_list>
#include <utility>

#include "tandem/transport/qos_loader.hpp"

namespace tandem::transport::qos_xml {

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


class Parser {
 public:
  explicit Parser(std::string source) : file_(std::move(source)) {}

  std::vector<Partial> parse_document(std::string_view xml) const {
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
        out.push_back(parse_profile(pe, lib_name, out));
      }
    }
    if (out.empty()) throw QosError(QosErrorKind::MissingProfile, file_, root->GetLineNum(), "", "", "the file defines no profile");
    return out;
  }


 private:
  using ReadPolicy = void (Parser::*)(const XMLElement*, Partial&, const std::string&) const;
  struct PolicyReader {
    const char* element;
    ReadPolicy read;
  };
  // The policies of <topic_qos> and their readers, in the order errors list them.
  static const PolicyReader kPolicies[];

  // One <qos_profile> of library `lib_name`; `earlier` are the profiles before it in the file.
  Partial parse_profile(const XMLElement* pe, const std::string& lib_name, const std::vector<Partial>& earlier) const {
    const char* pname = pe->Attribute("name");
    const std::string qualified = lib_name + "::" + (pname ? pname : "");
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
      p.base = b.find("::") == std::string::npos ? lib_name + "::" + b : b;
      p.base_line = pe->GetLineNum();
      if (b.empty()) throw error(QosErrorKind::BadValue, pe, qualified, "", "base_name is empty");
    }
    for (const auto& q : earlier) {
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
    return p;
  }

  // <topic_qos>: each child is a policy, given at most once; refused policies name why.
  void parse_topic_qos(const XMLElement* tq, Partial& p) const;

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

  // A policy of a <kind> and one duration (reliability: max_blocking_time; liveliness:
  // lease_duration).
  template <class E>
  void kind_and_duration(const XMLElement* pe, Partial& p, const std::string& pol, const char* duration,
                         Setting<E> Partial::*kind, Setting<int64_t> Partial::*length,
                         std::initializer_list<std::pair<const char*, E>> accepted,
                         std::initializer_list<std::pair<const char*, const char*>> refused) const {
    children(pe, {"kind", duration}, p.name, pol, [&](const XMLElement* c, const std::string& w) {
      if (std::string(c->Name()) == "kind") {
        set(p.*kind, parse_kind<E>(c, p.name, w, accepted, refused), c);
      } else {
        set(p.*length, parse_duration(c, p.name, w), c);
      }
    });
  }

  void reliability(const XMLElement* pe, Partial& p, const std::string& pol) const {
    kind_and_duration<Reliability>(pe, p, pol, "max_blocking_time", &Partial::reliability, &Partial::max_blocking_time_ns,
                                   {{"RELIABLE_RELIABILITY_QOS", Reliability::Reliable},
                                    {"BEST_EFFORT_RELIABILITY_QOS", Reliability::BestEffort}},
                                   {});
  }

  HistoryKind history_kind(const XMLElement* c, const std::string& prof, const std::string& w) const {
    return parse_kind<HistoryKind>(
        c, prof, w, {{"KEEP_LAST_HISTORY_QOS", HistoryKind::KeepLast}, {"KEEP_ALL_HISTORY_QOS", HistoryKind::KeepAll}},
        {});
  }

  void history(const XMLElement* pe, Partial& p, const std::string& pol) const {
    const std::string& prof = p.name;
    children(pe, {"kind", "depth"}, prof, pol, [&](const XMLElement* c, const std::string& w) {
      if (std::string(c->Name()) == "kind") {
        set(p.history, history_kind(c, prof, w), c);
      } else {
        set(p.history_depth, parse_int(c, prof, w, false, 1), c);
      }
    });
  }

  void durability(const XMLElement* pe, Partial& p, const std::string& pol) const {
    const std::string& prof = p.name;
    static constexpr const char* kNoService =
        "needs a durability service (Cyclone 0.10 has none; Fast DDS 2.9 needs its persistence plugin)";
    children(pe, {"kind"}, prof, pol, [&](const XMLElement* c, const std::string& w) {
      set(p.durability,
          parse_kind<Durability>(c, prof, w,
                                 {{"VOLATILE_DURABILITY_QOS", Durability::Volatile},
                                  {"TRANSIENT_LOCAL_DURABILITY_QOS", Durability::TransientLocal}},
                                 {{"TRANSIENT_DURABILITY_QOS", kNoService}, {"PERSISTENT_DURABILITY_QOS", kNoService}}),
          c);
    });
  }

  void durability_service(const XMLElement* pe, Partial& p, const std::string& pol) const {
    const std::string& prof = p.name;
    children(pe, {"history_kind", "history_depth", "service_cleanup_delay", "max_samples", "max_instances",
                  "max_samples_per_instance"},
             prof, pol, [&](const XMLElement* c, const std::string& w) {
               const std::string n = c->Name();
               if (n == "history_kind") {
                 set(p.ds_history_kind, history_kind(c, prof, w), c);
               } else if (n == "history_depth") {
                 set(p.ds_history_depth, parse_int(c, prof, w, false, 1), c);
               } else {
                 throw error(QosErrorKind::UnsupportedPolicy, c, prof, w,
                             "<" + n + "> is not carried by tandem's QosProfile (the mapping mirrors history and "
                                       "resource_limits into durability_service)");
               }
             });
  }

  void deadline(const XMLElement* pe, Partial& p, const std::string& pol) const {
    children(pe, {"period"}, p.name, pol,
             [&](const XMLElement* c, const std::string& w) { set(p.deadline_ns, parse_duration(c, p.name, w), c); });
  }

  void lifespan(const XMLElement* pe, Partial& p, const std::string& pol) const {
    children(pe, {"duration"}, p.name, pol,
             [&](const XMLElement* c, const std::string& w) { set(p.lifespan_ns, parse_duration(c, p.name, w), c); });
  }

  void latency_budget(const XMLElement* pe, Partial& p, const std::string& pol) const {
    children(pe, {"duration"}, p.name, pol, [&](const XMLElement* c, const std::string& w) {
      if (parse_duration(c, p.name, w) != 0) {
        throw error(QosErrorKind::UnsupportedPolicy, c, p.name, w,
                    "a non-zero latency_budget is not supported: Fast DDS 2.9 ignores it and Cyclone 0.10 switches "
                    "to its asynchronous write path (dds-runtime.md B.2.1)");
      }
    });
  }

  void liveliness(const XMLElement* pe, Partial& p, const std::string& pol) const {
    kind_and_duration<LivelinessKind>(
        pe, p, pol, "lease_duration", &Partial::liveliness, &Partial::liveliness_lease_ns,
        {{"AUTOMATIC_LIVELINESS_QOS", LivelinessKind::Automatic},
         {"MANUAL_BY_TOPIC_LIVELINESS_QOS", LivelinessKind::ManualByTopic}},
        {{"MANUAL_BY_PARTICIPANT_LIVELINESS_QOS", "not carried by tandem's QosProfile"}});
  }

  void resource_limits(const XMLElement* pe, Partial& p, const std::string& pol) const {
    children(pe, {"max_samples", "max_instances", "max_samples_per_instance"}, p.name, pol,
             [&](const XMLElement* c, const std::string& w) {
               const std::string n = c->Name();
               const int32_t v = parse_int(c, p.name, w, true, 1);
               if (n == "max_samples") set(p.max_samples, v, c);
               if (n == "max_instances") set(p.max_instances, v, c);
               if (n == "max_samples_per_instance") set(p.max_samples_per_instance, v, c);
             });
  }

  void representation(const XMLElement* pe, Partial& p, const std::string& pol) const {
    const std::string& prof = p.name;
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
  }

  void destination_order(const XMLElement* pe, Partial& p, const std::string& pol) const {
    children(pe, {"kind"}, p.name, pol, [&](const XMLElement* c, const std::string& w) {
      const std::string t = text(c, p.name, w);
      if (t == "BY_SOURCE_TIMESTAMP_DESTINATIONORDER_QOS") {
        throw error(QosErrorKind::VendorRefusal, c, p.name, w,
                    "BY_SOURCE_TIMESTAMP is not implemented by Fast DDS 2.9 (fastdds); profiles must hold on "
                    "every vendor");
      }
      if (t != "BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS") {
        throw error(QosErrorKind::BadValue, c, p.name, w,
                    "unknown kind '" + t + "' (expected BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS)");
      }
    });
  }

  std::string file_;
};

const Parser::PolicyReader Parser::kPolicies[] = {
    {"reliability", &Parser::reliability},
    {"history", &Parser::history},
    {"durability", &Parser::durability},
    {"durability_service", &Parser::durability_service},
    {"deadline", &Parser::deadline},
    {"lifespan", &Parser::lifespan},
    {"latency_budget", &Parser::latency_budget},
    {"liveliness", &Parser::liveliness},
    {"resource_limits", &Parser::resource_limits},
    {"representation", &Parser::representation},
    {"destination_order", &Parser::destination_order},
};

void Parser::parse_topic_qos(const XMLElement* tq, Partial& p) const {
  only_attributes(tq, {}, p.name, "");
  std::set<std::string> seen;
  for (const XMLElement* pe = tq->FirstChildElement(); pe; pe = pe->NextSiblingElement()) {
    const std::string pol = pe->Name();
    for (const Refused& r : kRefused) {
      if (pol == r.element) throw error(r.kind, pe, p.name, pol, std::string("<") + pol + "> is not supported: " + r.why);
    }
    if (!seen.insert(pol).second) throw error(QosErrorKind::BadValue, pe, p.name, pol, "policy given twice");
    only_attributes(pe, {}, p.name, pol);
    p.policies.insert(pol);
    const PolicyReader* reader = nullptr;
    for (const PolicyReader& r : kPolicies)
      if (pol == r.element) reader = &r;
    if (!reader) {
      std::string allowed;
      for (const PolicyReader& r : kPolicies) allowed += (allowed.empty() ? "" : ", ") + std::string(r.element);
      throw error(QosErrorKind::UnknownElement, pe, p.name, pol,
                  "unknown policy <" + pol + "> in <topic_qos> (allowed: " + allowed + ")");
    }
    (this->*reader->read)(pe, p, pol);
  }
}

}  // namespace

std::vector<Partial> parse_profiles(std::string_view xml, const std::string& source) {
  return Parser(source).parse_document(xml);
}

}  // namespace tandem::transport::qos_xml
