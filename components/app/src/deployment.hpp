// Deployments (deploy/*.json): which components run, in which processes, on which vendor and
// domain. The file is data; `tandem launch` starts one `tandem run` per process.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tandem/runtime/component.hpp"
#include "tandem/transport/transport.hpp"

namespace tandem::app {

struct ComponentSpec {
  uint32_t component_id = 0;  // 1-based position in the deployment's component list
  std::string name;
  std::string kind;
  nlohmann::json settings = nlohmann::json::object();
};

struct ProcessSpec {
  std::string name;
  std::string vendor;  // "fastdds", "cyclonedds", "local" or "default" (TANDEM_DDS, else the build default)
  std::vector<std::string> components;
  std::optional<transport::NetworkConfig> network;  // a process on a named host; default loopback
};

struct Deployment {
  std::string file;
  std::string name;
  uint32_t domain_id = 0;
  std::vector<ComponentSpec> components;
  std::vector<ProcessSpec> processes;

  const ComponentSpec& component(const std::string& name) const;
  const ProcessSpec& process(const std::string& name) const;
  std::vector<runtime::RosterMember> roster() const;
  /// The process that publishes RunConfig: the one hosting the first component (id 1).
  const ProcessSpec& run_owner() const;
};

/// Loads and checks a deployment: unknown keys, duplicate names, a component placed in no or
/// two processes, an unknown vendor, a "local" vendor split over several processes — each an
/// error naming the file and the JSON path.
Deployment load_deployment(const std::string& path);
Deployment parse_deployment(const nlohmann::json& j, const std::string& file);

/// The vendor a process spec resolves to.
transport::Vendor resolve_vendor(const std::string& name, const std::string& where);

/// The build's default vendor: Cyclone DDS when compiled in (lower latency on loopback,
/// dds-runtime.md A.4), else Fast DDS, else local.
transport::Vendor default_vendor();

}  // namespace tandem::app
