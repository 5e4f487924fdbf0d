// idl/topics.json reader (see topics.hpp).
#include "tandem/transport/topics.hpp"

#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "embedded_resources.hpp"
#include "file_text.hpp"
#include "tandem/transport/topic_types.hpp"

namespace tandem::transport {

std::optional<RunMode> parse_run_mode(std::string_view text) {
  if (text == "lockstep") return RunMode::Lockstep;
  if (text == "async") return RunMode::Async;
  return std::nullopt;
}

const char* to_string(RunMode m) { return m == RunMode::Lockstep ? "lockstep" : "async"; }

std::vector<std::string> topic_type_names() {
  std::vector<std::string> out;
  for_each_topic_type([&](auto tag) { out.push_back(decltype(tag)::type::kTypeName); });
  return out;
}

namespace {

// The @key field names of a generated type, in IDL order.
std::optional<std::vector<std::string>> key_fields_of(std::string_view type_name) {
  std::optional<std::vector<std::string>> keys;
  with_topic_type(type_name, [&](auto tag) {
    using T = typename decltype(tag)::type;
    keys.emplace();
    T sample{};
    T::visit(sample, [&](const auto& info, const auto&) {
      if (info.key) keys->push_back(info.name);
    });
  });
  return keys;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

namespace {

using nlohmann::json;

// Throws the table's errors: "<source>: <where>: <message>".
struct TableError {
  const std::string& source;
  [[noreturn]] void operator()(const std::string& where, const std::string& msg) const {
    throw TransportError(source + ": " + where + ": " + msg);
  }
};

void check_top_level(const json& doc, const TableError& fail) {
  if (!doc.is_object()) fail("top level", "expected an object with \"topics\"");
  for (const auto& [k, v] : doc.items()) {
    if (k == "_comment") {
      if (!v.is_string()) fail("_comment", "expected a string");
    } else if (k != "topics") {
      fail(k, "unknown top-level field (allowed: _comment, topics)");
    }
  }
  if (!doc.contains("topics") || !doc["topics"].is_array()) fail("topics", "expected an array");
}

// "qos": {"lockstep": "library::profile", "async": "library::profile"}.
void parse_qos_field(const json& e, const std::string& where, const TableError& fail, TopicInfo& t) {
  const json& q = e["qos"];
  if (!q.is_object()) fail(where, "field 'qos': expected an object {\"lockstep\": ..., \"async\": ...}");
  for (const auto& [k, v] : q.items()) {
    if (!parse_run_mode(k)) fail(where, "field 'qos': unknown run mode '" + k + "' (allowed: lockstep, async)");
    if (!v.is_string()) fail(where, "field 'qos." + k + "': expected a profile name");
    const std::string p = v.get<std::string>();
    const auto sep = p.find("::");
    if (sep == std::string::npos || sep == 0 || sep + 2 >= p.size() || p.find("::", sep + 2) != std::string::npos)
      fail(where, "field 'qos." + k + "': '" + p + "' is not of the form library::profile");
  }
  for (const char* m : {"lockstep", "async"}) {
    if (!q.contains(m)) fail(where, std::string("field 'qos': missing run mode '") + m + "'");
  }
  t.qos_lockstep = q["lockstep"].get<std::string>();
  t.qos_async = q["async"].get<std::string>();
}

// The optional fields: "writers" (component kinds or @roles) and "partition_by_key".
void parse_optional_fields(const json& e, const std::string& where, const TableError& fail, TopicInfo& t) {
  if (e.contains("writers")) {
    const json& w = e["writers"];
    if (!w.is_array()) fail(where, "field 'writers': expected an array of component kinds or @roles");
    t.writers.emplace();
    for (const json& x : w) {
      if (!x.is_string() || x.get<std::string>().empty())
        fail(where, "field 'writers': expected an array of component kinds or @roles");
      t.writers->push_back(x.get<std::string>());
    }
  }
  if (e.contains("partition_by_key")) {
    const json& p = e["partition_by_key"];
    if (!p.is_string() || p.get<std::string>().empty() ||
        p.get<std::string>().find_first_of("*?[]\\") != std::string::npos)
      fail(where, "field 'partition_by_key': expected a non-empty partition name prefix without wildcards");
    if (t.key.size() != 1) fail(where, "field 'partition_by_key': the topic must have exactly one key field");
    t.partition_by_key = p.get<std::string>();
  }
}

// One entry of "topics"; `names` are the topic names listed before it.
TopicInfo parse_topic(const json& e, const std::string& where, const TableError& fail, std::set<std::string>& names) {
  for (const auto& [k, v] : e.items()) {
    if (k != "name" && k != "type" && k != "key" && k != "rate_hz" && k != "qos" && k != "writers" &&
        k != "partition_by_key")
      fail(where, "unknown field '" + k + "' (allowed: name, type, key, rate_hz, qos, writers, partition_by_key)");
  }
  for (const char* req : {"name", "type", "key", "rate_hz", "qos"}) {
    if (!e.contains(req)) fail(where, std::string("missing field '") + req + "'");
  }
  TopicInfo t;
  if (!e["name"].is_string() || e["name"].get<std::string>().empty()) fail(where, "field 'name': expected a non-empty string");
  t.name = e["name"].get<std::string>();
  if (!names.insert(t.name).second) fail(where, "field 'name': topic '" + t.name + "' is listed twice");
  if (!e["type"].is_string()) fail(where, "field 'type': expected a string");
  t.type_name = e["type"].get<std::string>();
  const auto idl_keys = key_fields_of(t.type_name);
  if (!idl_keys) {
    fail(where, "field 'type': '" + t.type_name + "' is not a topic type of tandem_msgs.idl (known: " +
                    join(topic_type_names()) + ")");
  }
  if (!e["key"].is_array()) fail(where, "field 'key': expected an array of field names");
  for (const json& k : e["key"]) {
    if (!k.is_string()) fail(where, "field 'key': expected an array of field names");
    t.key.push_back(k.get<std::string>());
  }
  if (t.key != *idl_keys) {
    fail(where, "field 'key': [" + join(t.key) + "] differs from the @key fields of " + t.type_name + " in the IDL [" +
                    join(*idl_keys) + "]");
  }
  if (!e["rate_hz"].is_number_integer() || e["rate_hz"].get<int64_t>() < 0 || e["rate_hz"].get<int64_t>() > 1000) {
    fail(where, "field 'rate_hz': expected an integer in [0, 1000] (0 = on event)");
  }
  t.rate_hz = e["rate_hz"].get<int32_t>();
  parse_qos_field(e, where, fail, t);
  parse_optional_fields(e, where, fail, t);
  return t;
}

}  // namespace

TopicTable parse_topic_table(std::string_view text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e400
    throw TransportError(source + ": malformed JSON: " + e.what());
  }
  const TableError fail{source};
  check_top_level(doc, fail);
  TopicTable table;
  table.source_ = source;
  std::set<std::string> names;
  std::size_t index = 0;
  for (const json& e : doc["topics"]) {
    std::string where = "topics[" + std::to_string(index++) + "]";
    if (!e.is_object()) fail(where, "expected an object");
    if (e.contains("name") && e["name"].is_string()) where += " ('" + e["name"].get<std::string>() + "')";
    table.topics_.push_back(parse_topic(e, where, fail, names));
  }
  if (table.topics_.empty()) fail("topics", "the table lists no topic");
  return table;
}

std::vector<std::string> TopicInfo::writer_partitions(uint32_t k) const {
  if (partition_by_key.empty()) return {};
  return {partition_by_key + std::to_string(k)};
}

std::vector<std::string> TopicInfo::reader_partitions() const {
  if (partition_by_key.empty()) return {};
  return {"", partition_by_key + "*"};
}

const TopicInfo* TopicTable::find(std::string_view name) const {
  for (const auto& t : topics_)
    if (t.name == name) return &t;
  return nullptr;
}

const TopicInfo& TopicTable::at(std::string_view name) const {
  if (const TopicInfo* t = find(name)) return *t;
  std::vector<std::string> known;
  for (const auto& t : topics_) known.push_back(t.name);
  throw TransportError(source_ + ": no topic '" + std::string(name) + "' (known: " + join(known) + ")");
}

std::vector<const TopicInfo*> TopicTable::by_type(std::string_view type_name) const {
  std::vector<const TopicInfo*> out;
  for (const auto& t : topics_)
    if (t.type_name == type_name) out.push_back(&t);
  return out;
}

const QosProfile& TopicTable::qos(std::string_view topic, RunMode mode, const QosProfiles& profiles) const {
  const TopicInfo& t = at(topic);
  const std::string& name = t.qos_profile(mode);
  if (const QosProfile* p = profiles.find(name)) {
    if (auto missing = profiles.missing_policy(name)) {
      throw QosError(QosErrorKind::MissingPolicy, profiles.source(), 0, name, *missing,
                     "topic '" + t.name + "' uses this base profile, which does not state every policy");
    }
    return *p;
  }
  throw QosError(QosErrorKind::MissingProfile, profiles.source(), 0, name, "",
                 "topic '" + t.name + "' of " + source_ + " names this profile for mode " + to_string(mode) +
                     ", but the QoS file does not define it");
}

void TopicTable::check_profiles(const QosProfiles& profiles) const {
  for (const auto& t : topics_) {
    qos(t.name, RunMode::Lockstep, profiles);
    qos(t.name, RunMode::Async, profiles);
  }
}

TopicTable load_topic_table(const std::string& path) {
  const auto text = detail::read_file_text(path);
  if (!text) throw TransportError(path + ": cannot open the topic table");
  return parse_topic_table(*text, path);
}

std::string_view embedded_topics_json() { return std::string_view(embedded::kTopicsJson, embedded::kTopicsJsonSize); }

const TopicTable& default_topic_table() {
  static const TopicTable table = parse_topic_table(embedded_topics_json(), "<embedded idl/topics.json>");
  return table;
}

}  // namespace tandem::transport
