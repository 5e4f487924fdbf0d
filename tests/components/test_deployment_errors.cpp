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
  for (const char* f : {"single-process.json", "per-component.json", "mixed-vendor.json", "kinematic-single-process.json",
                        "three-hosts.json"}) {
    const auto d = tandem::app::load_deployment(kSrc + "/deploy/" + f);
    EXPECT_EQ(d.components.size(), 8u) << f;
    EXPECT_EQ(d.roster().front().component_id, 1u);
  }
  EXPECT_EQ(tandem::app::load_deployment(kSrc + "/deploy/per-component.json").processes.size(), 8u);
}

TEST(Deployment, AsyncHookCouplingSplitAcrossProcessesIsNamed) {
  tandem::app::register_builtin_components();
  // The physics in one process, or everything in one: nothing to say.
  for (const char* f : {"single-process.json", "physics-process.json", "kinematic-single-process.json"})
    EXPECT_EQ(tandem::app::async_hook_coupling_warning(tandem::app::load_deployment(kSrc + "/deploy/" + f)), "") << f;
  // One process per component: both helicopters are split from the cable, each named.
  const std::string w =
      tandem::app::async_hook_coupling_warning(tandem::app::load_deployment(kSrc + "/deploy/per-component.json"));
  EXPECT_NE(w.find("per-component.json"), std::string::npos) << w;
  EXPECT_NE(w.find("heli1 (process heli1) and cable (process cable)"), std::string::npos) << w;
  EXPECT_NE(w.find("heli2 (process heli2) and cable (process cable)"), std::string::npos) << w;
  EXPECT_NE(w.find("physics-process.json"), std::string::npos) << w;
  // Only heli2 moved out of the physics process: only it is named.
  auto j = tandem::config::read_json_file(kSrc + "/deploy/physics-process.json");
  j["processes"][0]["components"] = {"heli1", "cable"};
  j["processes"][1]["components"] = {"controller", "heli2"};
  const std::string w2 = tandem::app::async_hook_coupling_warning(tandem::app::parse_deployment(j, "deploy/test.json"));
  EXPECT_EQ(w2.find("heli1"), std::string::npos) << w2;
  EXPECT_NE(w2.find("heli2 (process controller) and cable (process physics)"), std::string::npos) << w2;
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
  j["processes"][3]["hostname"] = "10.0.0.1";
  EXPECT_NE(error_of(j).find("$.processes[3].hostname: unknown key"), std::string::npos);
  auto k = per_component();
  k["domain_id"] = 300;
  EXPECT_NE(error_of(k).find("$.domain_id: value 300 is outside [0, 232]"), std::string::npos);
}

TEST(Deployment, RecorderProcessMustNameAProcess) {
  auto j = per_component();
  j["recorder_process"] = "monitr";
  EXPECT_NE(error_of(j).find("$.recorder_process: names no process 'monitr' (processes: heli1, "), std::string::npos);
  j["recorder_process"] = 3;
  EXPECT_NE(error_of(j).find("$.recorder_process: expected a string"), std::string::npos);
}

// ---- hosts (deploy/three-hosts.json) ------------------------------------------------------

namespace {

nlohmann::json three_hosts() {
  tandem::app::register_builtin_components();
  return tandem::config::read_json_file(kSrc + "/deploy/three-hosts.json");
}

}  // namespace

TEST(DeploymentHosts, ThreeHostsPlacesProcessesAndBuildsEachHostsNetwork) {
  const auto d = tandem::app::parse_deployment(three_hosts(), "deploy/three-hosts.json");
  ASSERT_EQ(d.hosts.size(), 3u);
  // Every process has a host, and the network of its host: pinned to the host's address, its
  // own address first among the peers (the other processes on the machine), no multicast.
  for (const auto& p : d.processes) {
    ASSERT_TRUE(p.network) << p.name;
    const auto& h = d.host(p.host);
    EXPECT_EQ(p.network->interface_address, h.interface_address) << p.name;
    EXPECT_FALSE(p.network->multicast_on_interface) << p.name;
    // Named hosts talk through their interfaces, never through same-host shared memory.
    EXPECT_FALSE(p.network->same_host_shared_memory) << p.name;
    ASSERT_FALSE(p.network->peers.empty());
    EXPECT_EQ(p.network->peers.front(), h.interface_address) << p.name;
  }
  // Peers given by host name resolve to the hosts' addresses, each once.
  const auto& ground = d.host("ground");
  EXPECT_EQ(ground.network.peers,
            (std::vector<std::string>{ground.interface_address, d.host("air1").interface_address,
                                      d.host("air2").interface_address}));
  // Each helicopter on a host of its own; the host's processes are what `launch --host` starts.
  EXPECT_EQ(d.process("heli1").host, "air1");
  EXPECT_EQ(d.process("heli2").host, "air2");
  std::vector<std::string> on_ground;
  for (const auto* p : d.processes_on("ground")) on_ground.push_back(p->name);
  EXPECT_EQ(on_ground, (std::vector<std::string>{"cable", "ground"}));
  EXPECT_EQ(d.processes_on("").size(), d.processes.size());
  // A deployment without hosts stays on loopback.
  const auto single = tandem::app::load_deployment(kSrc + "/deploy/per-component.json");
  EXPECT_TRUE(single.hosts.empty());
  EXPECT_FALSE(single.processes.front().network);
  // ... with the default network, where same-host shared memory is allowed.
  EXPECT_TRUE(tandem::transport::NetworkConfig{}.same_host_shared_memory);
}

TEST(DeploymentHosts, PeersMayBeAddressesAndMulticastMayBeAllowed) {
  auto j = three_hosts();
  j["network"]["multicast"] = true;
  j["network"]["hosts"][0]["peers"] = {"10.11.0.2", "ground", "192.168.5.9", "air1"};
  const auto d = tandem::app::parse_deployment(j, "deploy/test.json");
  const auto& h = d.host("air1");
  EXPECT_TRUE(h.network.multicast_on_interface);
  EXPECT_EQ(h.network.peers, (std::vector<std::string>{"10.11.0.1", "10.11.0.2", "10.11.0.3", "192.168.5.9"}));
}

TEST(DeploymentHosts, BadHostEntriesAreNamed) {
  auto j = three_hosts();
  j["network"]["hosts"][1]["interface"] = "air2.local";
  EXPECT_NE(error_of(j).find("$.network.hosts[1].interface: 'air2.local' is not an IPv4 address"), std::string::npos);
  j = three_hosts();
  j["network"]["hosts"][1]["interface"] = "239.255.0.1";
  EXPECT_NE(error_of(j).find("$.network.hosts[1].interface: '239.255.0.1' is not a unicast host address"), std::string::npos);
  j = three_hosts();
  j["network"]["hosts"][2]["interface"] = "10.11.0.1";
  EXPECT_NE(error_of(j).find("$.network.hosts[2].interface: address 10.11.0.1 is already host 'air1'"), std::string::npos);
  j = three_hosts();
  j["network"]["hosts"][2]["name"] = "air1";
  EXPECT_NE(error_of(j).find("$.network.hosts[2].name: duplicate host name 'air1'"), std::string::npos);
  j = three_hosts();
  j["network"]["hosts"][0].erase("peers");
  EXPECT_NE(error_of(j).find("$.network.hosts[0].peers: missing"), std::string::npos);
  j = three_hosts();
  j["network"]["hosts"][0].erase("interface");
  EXPECT_NE(error_of(j).find("$.network.hosts[0].interface: missing"), std::string::npos);
  j = three_hosts();
  j["network"]["hosts"][0]["peers"][1] = "grund";
  EXPECT_NE(error_of(j).find("$.network.hosts[0].peers[1]: 'grund' is neither a host of this deployment nor an IPv4 address"),
            std::string::npos);
  j = three_hosts();
  j["network"]["hosts"][0]["address"] = "10.11.0.1";
  EXPECT_NE(error_of(j).find("$.network.hosts[0].address: unknown key"), std::string::npos);
  j = three_hosts();
  j["network"]["hosts"] = nlohmann::json::array();
  EXPECT_NE(error_of(j).find("$.network.hosts: a network block needs at least one host"), std::string::npos);
  j = three_hosts();
  j["network"]["multicast"] = "no";
  EXPECT_NE(error_of(j).find("$.network.multicast: expected true or false"), std::string::npos);
}

TEST(DeploymentHosts, HostsThatCannotDiscoverEachOtherAreNamed) {
  auto j = three_hosts();
  j["network"]["hosts"][0]["peers"] = {"ground"};  // air1 no longer names air2 ...
  EXPECT_NO_THROW(tandem::app::parse_deployment(j, "deploy/test.json"));  // ... but air2 names air1
  j["network"]["hosts"][1]["peers"] = {"ground"};
  EXPECT_NE(error_of(j).find("$.network.hosts: hosts 'air1' and 'air2' would never discover each other"), std::string::npos);
  j["network"]["multicast"] = true;  // multicast discovery needs no peers
  EXPECT_NO_THROW(tandem::app::parse_deployment(j, "deploy/test.json"));
}

TEST(DeploymentHosts, ProcessWithoutOrWithAnUnknownHostIsNamed) {
  auto j = three_hosts();
  j["processes"][1].erase("host");
  EXPECT_NE(error_of(j).find("$.processes[1].host: missing"), std::string::npos);
  j = three_hosts();
  j["processes"][2]["host"] = "air3";
  EXPECT_NE(error_of(j).find("$.processes[2].host: names no host 'air3' of $.network.hosts (hosts: air1, air2, ground)"),
            std::string::npos);
  auto k = per_component();
  k["processes"][0]["host"] = "air1";
  EXPECT_NE(error_of(k).find("$.processes[0].host: the deployment has no \"network\" block naming its hosts"),
            std::string::npos);
  const auto d = tandem::app::parse_deployment(three_hosts(), "deploy/three-hosts.json");
  try {
    d.host("air3");
    ADD_FAILURE() << "no error for an unknown host";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no host named 'air3' (hosts: air1, air2, ground)"), std::string::npos) << e.what();
  }
}
