// components/app/security_plan: the permissions follow the topic table's writers and the
// deployment (who may write what), and a process started with another deployment's PKI is told.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "deployment.hpp"
#include "security_plan.hpp"
#include "tandem/app/builtin_components.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/transport/vendor.hpp"

namespace fs = std::filesystem;
using namespace tandem;
using namespace tandem::app;

namespace {

Deployment per_component() {
  register_builtin_components();
  return load_deployment(std::string(TANDEM_SOURCE_DIR) + "/deploy/per-component.json");
}

std::vector<std::string> publishes(const Deployment& d, const std::string& process) {
  auto p = process_grant(d, d.process(process), transport::default_topic_table()).publish;
  std::sort(p.begin(), p.end());
  return p;
}

using V = std::vector<std::string>;

TEST(SecurityPlan, OnlyTheControllerWritesVelocityCommands) {
  const Deployment d = per_component();
  for (const auto& p : d.processes) {
    const V pub = publishes(d, p.name);
    const bool writes = std::count(pub.begin(), pub.end(), "tandem/velocity_command") > 0;
    EXPECT_EQ(writes, p.name == "controller") << p.name;
  }
  EXPECT_EQ(publishes(d, "controller"), (V{"tandem/formation_telemetry", "tandem/progress", "tandem/velocity_command"}));
}

TEST(SecurityPlan, EachProcessWritesWhatItsKindsWrite) {
  const Deployment d = per_component();
  // heli1 hosts component 1, so it also publishes RunConfig; heli2 does not.
  // (Vehicle states: per partition, below.)
  EXPECT_EQ(publishes(d, "heli1"), (V{"tandem/progress", "tandem/run_config"}));
  EXPECT_EQ(publishes(d, "heli2"), (V{"tandem/progress"}));
  EXPECT_EQ(publishes(d, "obstacles"), (V{"tandem/obstacle_track", "tandem/obstacle_tracks", "tandem/progress"}));
  EXPECT_EQ(publishes(d, "monitor"), (V{"tandem/progress"}));
}

// The one partition rule of a grant (tandem/vehicle_state is the table's one partitioned topic).
security::IdentitySpec::PartitionRule vehicle_rule(const security::IdentitySpec& id) {
  EXPECT_EQ(id.partition_rules.size(), 1u) << id.name;
  return id.partition_rules.empty() ? security::IdentitySpec::PartitionRule{} : id.partition_rules.front();
}

TEST(SecurityPlan, EachHelicopterPublishesVehicleStatesOnlyInItsOwnPartition) {
  const Deployment d = per_component();
  const auto& topics = transport::default_topic_table();
  for (const auto& p : d.processes) {
    const auto rule = vehicle_rule(process_grant(d, p, topics));
    EXPECT_EQ(rule.topic, "tandem/vehicle_state");
    // Every process reads the vehicles' partitions and the default one.
    EXPECT_EQ(rule.subscribe, (V{"", "vehicle-*"})) << p.name;
    const V want = p.name == "heli1" ? V{"vehicle-1"} : p.name == "heli2" ? V{"vehicle-2"} : V{};
    EXPECT_EQ(rule.publish, want) << p.name;
  }
  // Both helicopters in one process: both partitions, never the default one.
  register_builtin_components();
  const Deployment one = load_deployment(std::string(TANDEM_SOURCE_DIR) + "/deploy/single-process.json");
  EXPECT_EQ(vehicle_rule(process_grant(one, one.processes.front(), topics)).publish, (V{"vehicle-1", "vehicle-2"}));
}

TEST(SecurityPlan, PermissionsDocumentPutsThePartitionRuleFirst) {
  const Deployment d = per_component();
  const auto id = process_grant(d, d.process("heli1"), transport::default_topic_table());
  const std::string xml = security::permissions_xml(id, "CN=tandem-heli1", "2020-01-01T00:00:00", "2030-01-01T00:00:00");
  const auto partition_rule = xml.find("<partition>vehicle-1</partition>");
  ASSERT_NE(partition_rule, std::string::npos) << xml;
  EXPECT_EQ(xml.find("vehicle-2"), std::string::npos) << xml;
  // Fast DDS 2.9.1 judges a writer by the first allow_rule naming its topic: the general rule,
  // whose criteria are in the default partition, must come after the partitioned one.
  EXPECT_LT(partition_rule, xml.find("<topic>tandem/run_config</topic>")) << xml;
}

TEST(SecurityPlan, RecorderReadsAllWritesNothingAndSourcesWriteTracksOnly) {
  const Deployment d = per_component();
  const security::PkiSpec spec = security_plan(d, transport::default_topic_table(), {"ext1"});
  // Two halves per identity: 8 processes + recorder + one source.
  EXPECT_EQ(spec.identities.size(), 2u * 10u);
  for (const auto& id : spec.identities) {
    if (id.common_name == "tandem-recorder") {
      EXPECT_TRUE(id.publish.empty());
      EXPECT_EQ(id.subscribe, V{"*"});
      EXPECT_TRUE(vehicle_rule(id).publish.empty());
      EXPECT_EQ(vehicle_rule(id).subscribe, (V{"", "vehicle-*"}));
    }
    if (id.common_name == "ext1") {
      EXPECT_EQ(id.publish, (V{"tandem/obstacle_track", "tandem/obstacle_tracks"}));
    }
  }
  EXPECT_THROW(security_plan(d, transport::default_topic_table(), std::vector<std::string>{"bad/name"}), config::ConfigError);
}

TEST(SecurityPlan, CycloneIdentitiesSortLowerSoThatCycloneStartsMixedHandshakes) {
  using transport::Vendor;
  EXPECT_EQ(identity_name("tandem-heli1", Vendor::CycloneDds), "tandem-heli1.lower");
  EXPECT_EQ(identity_name("tandem-heli1", Vendor::FastDds), "tandem-heli1.upper");
}

TEST(SecurityPlan, AnotherDeploymentsPkiIsRefusedNamingTheTopic) {
  const Deployment d = per_component();
  const fs::path dir = fs::temp_directory_path() / ("tandem-plan-test-" + std::to_string(getpid()));
  security::create_pki(dir.string(), security_plan(d, transport::default_topic_table(), {}));
  EXPECT_NO_THROW(process_security(dir.string(), d, d.process("controller"), transport::Vendor::CycloneDds));
  // The same processes, but the mission now runs inside the controller's process.
  nlohmann::json j = config::read_json_file(d.file);
  auto& procs = j["processes"];
  for (auto it = procs.begin(); it != procs.end(); ++it)
    if ((*it)["name"] == "mission") {
      procs.erase(it);
      break;
    }
  for (auto& p : procs)
    if (p["name"] == "controller") p["components"].push_back("mission");
  const Deployment merged = parse_deployment(j, "merged.json");
  try {
    process_security(dir.string(), merged, merged.process("controller"), transport::Vendor::CycloneDds);
    ADD_FAILURE() << "no error";
  } catch (const security::SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("does not match the deployment: its publish rule lacks 'tandem/reference'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(process_security(dir.string(), d, d.process("heli1"), transport::Vendor::Local),
               config::ConfigError);
  fs::remove_all(dir);
}

}  // namespace
