// The topic table: the shipped idl/topics.json against the generated types (at compile time and
// at run time), lookups, profile resolution, and strict errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include "tandem/msg/messages.hpp"
#include "tandem/transport/generated/topics_json_types.hpp"
#include "tandem/transport/topic_types.hpp"
#include "tandem/transport/topics.hpp"

namespace tandem::transport {
namespace {

// --- compile time: topics.json names exactly the types of tandem::msg::TopicTypes -----------

template <std::size_t... I>
constexpr bool every_topic_type_is_in_the_table(std::index_sequence<I...>) {
  auto listed = [](std::string_view n) {
    for (std::string_view t : generated::kTopicsJsonTypeNames)
      if (t == n) return true;
    return false;
  };
  return (listed(std::tuple_element_t<I, msg::TopicTypes>::kTypeName) && ...);
}
template <std::size_t... I>
constexpr bool every_table_type_is_a_topic_type(std::index_sequence<I...>) {
  for (std::string_view t : generated::kTopicsJsonTypeNames) {
    if (!((t == std::string_view(std::tuple_element_t<I, msg::TopicTypes>::kTypeName)) || ...)) return false;
  }
  return true;
}
constexpr auto kTypeIndices = std::make_index_sequence<std::tuple_size_v<msg::TopicTypes>>{};
static_assert(every_topic_type_is_in_the_table(kTypeIndices),
              "a struct of tandem_msgs.idl that is published (header or key) has no topic in idl/topics.json");
static_assert(every_table_type_is_a_topic_type(kTypeIndices),
              "idl/topics.json names a type that is not a topic type of tandem_msgs.idl");

// --- the shipped table ------------------------------------------------------------------------

TEST(TopicTable, ShippedTableCoversEveryTopicTypeAtRunTime) {
  const TopicTable& t = default_topic_table();
  std::set<std::string> table_types, idl_types;
  for (const auto& info : t.topics()) table_types.insert(info.type_name);
  for (const auto& n : topic_type_names()) idl_types.insert(n);
  EXPECT_EQ(table_types, idl_types);
  EXPECT_EQ(t.topics().size(), generated::kTopicsJsonTypeNames.size());
}

TEST(TopicTable, EmbeddedCopyIsTheSourceFile) {
  const char* src = std::getenv("TANDEM_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  std::ifstream in(std::string(src) + "/idl/topics.json", std::ios::binary);
  ASSERT_TRUE(in);
  std::ostringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), std::string(embedded_topics_json())) << "rebuild: the embedded copy is stale";
  const TopicTable loaded = load_topic_table(std::string(src) + "/idl/topics.json");
  EXPECT_EQ(loaded.topics().size(), default_topic_table().topics().size());
}

TEST(TopicTable, LookupByNameAndByType) {
  const TopicTable& t = default_topic_table();
  const TopicInfo& vs = t.at("tandem/vehicle_state");
  EXPECT_EQ(vs.type_name, msg::VehicleState::kTypeName);
  EXPECT_EQ(vs.key, std::vector<std::string>{"vehicle_id"});
  EXPECT_EQ(vs.rate_hz, 1000);
  EXPECT_TRUE(vs.keyed());
  EXPECT_EQ(vs.spec().name, "tandem/vehicle_state");
  EXPECT_EQ(t.find("tandem/nope"), nullptr);
  const auto by_type = t.by_type(msg::ObstacleTrack::kTypeName);
  ASSERT_EQ(by_type.size(), 1u);
  EXPECT_EQ(by_type[0]->name, "tandem/obstacle_track");
  EXPECT_EQ(by_type[0]->key, (std::vector<std::string>{"source_id", "track_id"}));
  EXPECT_TRUE(t.by_type("tandem::msg::Nope").empty());
  try {
    t.at("tandem/nope");
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("tandem/vehicle_state"), std::string::npos) << e.what();
  }
}

TEST(TopicTable, VehicleStatesArePartitionedByVehicle) {
  const TopicTable& t = default_topic_table();
  const TopicInfo& vs = t.at("tandem/vehicle_state");
  EXPECT_EQ(vs.writer_partitions(2), std::vector<std::string>{"vehicle-2"});
  EXPECT_EQ(vs.reader_partitions(), (std::vector<std::string>{"", "vehicle-*"}));
  for (const auto& info : t.topics()) {  // the only one: every other topic stays in the default partition
    if (info.name == vs.name) continue;
    EXPECT_TRUE(info.reader_partitions().empty()) << info.name;
    EXPECT_TRUE(info.writer_partitions(1).empty()) << info.name;
  }
}

TEST(TopicTable, ProfilePerMode) {
  const TopicTable& t = default_topic_table();
  const QosProfiles& q = default_qos_profiles();
  EXPECT_EQ(t.qos("tandem/vehicle_state", RunMode::Lockstep, q).name, "lockstep::Frame");
  EXPECT_EQ(t.qos("tandem/vehicle_state", RunMode::Async, q).name, "async::State");
  EXPECT_EQ(t.qos("tandem/velocity_command", RunMode::Async, q).name, "async::Command");
  EXPECT_EQ(t.qos("tandem/progress", RunMode::Lockstep, q).name, "lockstep::Progress");
  EXPECT_EQ(parse_run_mode("async"), RunMode::Async);
  EXPECT_EQ(parse_run_mode("lockstep"), RunMode::Lockstep);
  EXPECT_FALSE(parse_run_mode("Lockstep"));
}

TEST(TopicTable, MissingProfileNamesBothFiles) {
  const std::string json = R"({"topics": [{"name": "a", "type": "tandem::msg::PayloadState", "key": [],
      "rate_hz": 10, "qos": {"lockstep": "lockstep::Frame", "async": "async::Nope"}}]})";
  const TopicTable t = parse_topic_table(json, "mine.json");
  try {
    t.check_profiles(default_qos_profiles());
    FAIL();
  } catch (const QosError& e) {
    EXPECT_EQ(e.kind(), QosErrorKind::MissingProfile);
    EXPECT_NE(std::string(e.what()).find("mine.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("async::Nope"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("embedded qos/profiles.xml"), std::string::npos) << e.what();
  }
}

// --- strict errors: each names the file, the entry and the field -----------------------------

std::string error_of(const std::string& json) {
  try {
    parse_topic_table(json, "bad_topics.json");
  } catch (const TransportError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an error for " << json;
  return "";
}

std::string entry(const std::string& override_fields) {
  std::string e = R"({"name": "x/y", "type": "tandem::msg::VehicleState", "key": ["vehicle_id"], "rate_hz": 100,
      "qos": {"lockstep": "lockstep::Frame", "async": "async::State"})";
  return R"({"topics": [)" + e + override_fields + "}]}";
}

TEST(TopicTable, StrictErrors) {
  struct Case {
    std::string json;
    std::string must_contain;
  };
  const Case cases[] = {
      {"{not json", "malformed JSON"},
      {R"({"topics": [], "extra": 1})", "unknown top-level field"},
      {R"({"topics": []})", "lists no topic"},
      {entry(R"(, "colour": "red")"), "topics[0] ('x/y'): unknown field 'colour'"},
      {entry(R"(, "writers": "controller")"), "topics[0] ('x/y'): field 'writers': expected an array"},
      {entry(R"(, "writers": [""])"), "topics[0] ('x/y'): field 'writers': expected an array"},
      {entry(R"(, "partition_by_key": "v*")"), "topics[0] ('x/y'): field 'partition_by_key': expected a non-empty"},
      {entry(R"(, "partition_by_key": 3)"), "topics[0] ('x/y'): field 'partition_by_key': expected a non-empty"},
      {R"({"topics": [{"name": "x/y", "type": "tandem::msg::PayloadState", "key": [], "rate_hz": 1, "partition_by_key": "p-", "qos": {"lockstep": "a::b", "async": "a::b"}}]})",
       "field 'partition_by_key': the topic must have exactly one key field"},
      {R"({"topics": [{"name": "x/y", "type": "tandem::msg::VehicleState", "key": ["vehicle_id"], "qos": {}}]})",
       "missing field 'rate_hz'"},
      {R"({"topics": [{"name": "x/y", "type": "tandem::msg::Nope", "key": [], "rate_hz": 1, "qos": {"lockstep": "a::b", "async": "a::b"}}]})",
       "field 'type': 'tandem::msg::Nope' is not a topic type"},
      {R"({"topics": [{"name": "x/y", "type": "tandem::msg::VehicleState", "key": ["header"], "rate_hz": 1, "qos": {"lockstep": "a::b", "async": "a::b"}}]})",
       "field 'key': [header] differs from the @key fields of tandem::msg::VehicleState in the IDL [vehicle_id]"},
      {R"({"topics": [{"name": "x/y", "type": "tandem::msg::VehicleState", "key": ["vehicle_id"], "rate_hz": 2.5, "qos": {"lockstep": "a::b", "async": "a::b"}}]})",
       "field 'rate_hz'"},
      {R"({"topics": [{"name": "x/y", "type": "tandem::msg::VehicleState", "key": ["vehicle_id"], "rate_hz": 1, "qos": {"lockstep": "a::b", "turbo": "a::b"}}]})",
       "unknown run mode 'turbo'"},
      {R"({"topics": [{"name": "x/y", "type": "tandem::msg::VehicleState", "key": ["vehicle_id"], "rate_hz": 1, "qos": {"lockstep": "Frame", "async": "a::b"}}]})",
       "'Frame' is not of the form library::profile"},
      {R"({"topics": [{"name": "x/y", "type": "tandem::msg::VehicleState", "key": ["vehicle_id"], "rate_hz": 1, "qos": {"lockstep": "a::b"}}]})",
       "missing run mode 'async'"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.json);
    EXPECT_NE(e.find("bad_topics.json"), std::string::npos) << e;
    EXPECT_NE(e.find(c.must_contain), std::string::npos) << "error: " << e << "\nexpected to contain: " << c.must_contain;
  }
  const std::string dup = R"({"topics": [
    {"name": "x/y", "type": "tandem::msg::PayloadState", "key": [], "rate_hz": 1, "qos": {"lockstep": "a::b", "async": "a::b"}},
    {"name": "x/y", "type": "tandem::msg::PayloadState", "key": [], "rate_hz": 1, "qos": {"lockstep": "a::b", "async": "a::b"}}]})";
  EXPECT_NE(error_of(dup).find("topics[1] ('x/y'): field 'name': topic 'x/y' is listed twice"), std::string::npos)
      << error_of(dup);
}

TEST(TopicTypes, DispatchByNameReachesEveryType) {
  std::size_t n = 0;
  for (const auto& name : topic_type_names()) {
    bool reached = false;
    EXPECT_TRUE(with_topic_type(name, [&](auto tag) { reached = decltype(tag)::type::kTypeName == name; })) << name;
    EXPECT_TRUE(reached) << name;
    ++n;
  }
  EXPECT_EQ(n, std::tuple_size_v<msg::TopicTypes>);
  EXPECT_FALSE(with_topic_type("tandem::msg::Vec3", [](auto) {}));
}

}  // namespace
}  // namespace tandem::transport
