#include <gtest/gtest.h>

#include "deployment.hpp"
#include "tandem/app/builtin_components.hpp"
#include "tandem/shells/shells.hpp"
#include "tandem/common/json_reader.hpp"

namespace {

const std::string kSrc = std::getenv("TANDEM_SOURCE_DIR") ? std::getenv("TANDEM_SOURCE_DIR") : ".";

nlohmann::json per_component() {
  tandem::app::register_builtin_components();
  return tandem::config::read_json_file(kSrc + "/deploy/per-component.json");
}

std::string error_of(const nlohmann::json& j) {
  try {
    tandem::app::parse_deployment(j, "deploy/test.json");
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("deploy/test.json"), std::string::npos) << m;
    return m;
  }
  ADD_FAILURE() << "deployment accepted";
  return {};
}

}  // namespace

TEST(Deployment, ShippedDeploymentsLoad) {
  tandem::app::register_builtin_components();
  for (const char* f : {"single-process.json", "per-component.json", "mixed-vendor.json", "kinematic-single-process.json"}) {
    const auto d = tandem::app::load_deployment(kSrc + "/deploy/" + f);
    EXPECT_EQ(d.components.size(), 8u) << f;
    EXPECT_EQ(d.roster().front().component_id, 1u);
  }
  EXPECT_EQ(tandem::app::load_deployment(kSrc + "/deploy/per-component.json").processes.size(), 8u);
}

TEST(Deployment, UnknownKindIsNamed) {
  auto j = per_component();
  j["components"][2]["kind"] = "cabel";
  EXPECT_NE(error_of(j).find("$.components[2].kind: unknown component kind 'cabel'"), std::string::npos);
}

TEST(Deployment, DuplicateComponentIsNamed) {
  auto j = per_component();
  j["components"][1]["name"] = "heli1";
  EXPECT_NE(error_of(j).find("duplicate component name 'heli1'"), std::string::npos);
}

TEST(Deployment, UnplacedAndDoublyPlacedComponentsAreNamed) {
  auto j = per_component();
  j["processes"].erase(j["processes"].begin() + 2);  // the cable's process
  EXPECT_NE(error_of(j).find("component 'cable' is placed in no process"), std::string::npos);
  auto k = per_component();
  k["processes"][0]["components"].push_back("heli2");
  EXPECT_NE(error_of(k).find("$.processes[1].components: component 'heli2' is already placed in process 'heli1'"), std::string::npos);
}

TEST(Deployment, UnknownVendorAndSplitLocalAreNamed) {
  auto j = per_component();
  j["processes"][0]["vendor"] = "opendds";
  EXPECT_NE(error_of(j).find("$.processes[0].vendor: unknown vendor 'opendds'"), std::string::npos);
  auto k = per_component();
  for (auto& p : k["processes"]) p["vendor"] = "local";
  EXPECT_NE(error_of(k).find("vendor 'local' is in-process only"), std::string::npos);
}

TEST(Deployment, UnknownKeyAndBadDomainAreNamed) {
  auto j = per_component();
  j["processes"][3]["host"] = "10.0.0.1";
  EXPECT_NE(error_of(j).find("$.processes[3].host: unknown key"), std::string::npos);
  auto k = per_component();
  k["domain_id"] = 300;
  EXPECT_NE(error_of(k).find("$.domain_id: value 300 is outside [0, 232]"), std::string::npos);
}
