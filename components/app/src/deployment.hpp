// Deployments (deploy/*.json): which components run, in which processes, on which vendor and
// domain, and on which host. The file is data; `tandem launch` starts one `tandem run` per
// process (`--host NAME`: only the processes of that host).
//
// Hosts: a deployment without a "network" block runs on one machine, every participant pinned
// to loopback. With one, "network.hosts" names each machine's interface address and its
// unicast discovery peers, and every process names its "host"; its participants are pinned to
// that address and discover the others by unicast only (no multicast unless
// "network.multicast" is true). See deploy/README.md.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tandem/runtime/component.hpp"
#include "tandem/transport/transport.hpp"

namespace tandem::app {

/// The built-in component kinds the host treats specially (which process shows progress, warns
/// about a split hook coupling, reads ignored live tracks...); every other registered kind is
/// Other. Parsed once, when the deployment is loaded, so the host never compares kind strings.
enum class ComponentKind {
  Helicopter,
  KinematicVehicle,
  Cable,
  Controller,
  Mission,
  Obstacles,
  TrackPlayer,
  Wind,
  Monitor,
  Recorder,
  Ros2Bridge,
  Other,  // registered by someone else (a test, a plug-in)
};

/// The registered name of a built-in kind ("track_player"); "" for Other.
const char* kind_name(ComponentKind k);
/// The built-in kind registered under `name`, else Other.
ComponentKind parse_component_kind(const std::string& name);

struct ComponentSpec {
  uint32_t component_id = 0;  // 1-based position in the deployment's component list
  std::string name;
  std::string kind;           // the registered kind name (the roster's)
  ComponentKind kind_id = ComponentKind::Other;
  nlohmann::json settings = nlohmann::json::object();
};

struct ProcessSpec {
  std::string name;
  std::string vendor;  // "fastdds", "cyclonedds", "local" or "default" (TANDEM_DDS, else the build default)
  std::vector<std::string> components;
  std::string host;                                 // empty when the deployment names no hosts
  std::optional<transport::NetworkConfig> network;  // the host's network; nullopt = loopback
};

struct HostSpec {
  std::string name;
  std::string interface_address;   // IPv4 address of the interface the host's participants use
  std::vector<std::string> peers;  // unicast peers as written: host names or IPv4 addresses
  transport::NetworkConfig network;  // what the host's participants get (own address + peers)
};

struct Deployment {
  std::string file;
  std::string name;
  uint32_t domain_id = 0;
  std::vector<ComponentSpec> components;
  std::vector<ProcessSpec> processes;
  std::vector<HostSpec> hosts;  // empty: one machine, loopback
  /// The process that hosts the recorder `--record` adds (a process of this deployment); empty:
  /// a process of its own (the one process of a one-process deployment).
  std::string recorder_process;

  const ComponentSpec& component(const std::string& name) const;
  const ProcessSpec& process(const std::string& name) const;
  const HostSpec& host(const std::string& name) const;  // error naming the known hosts
  /// The processes placed on `host` (every process when `host` is empty).
  std::vector<const ProcessSpec*> processes_on(const std::string& host) const;
  std::vector<runtime::RosterMember> roster() const;
  /// The process that hosts `component` (error naming the file if none: a loaded deployment
  /// places every component in exactly one).
  const ProcessSpec& process_of(const std::string& component) const;
  /// The process that publishes RunConfig: the one hosting the first component (id 1).
  const ProcessSpec& run_owner() const;
  /// Whether process `p` hosts a component of kind `k` (any process when `p` is null).
  bool has_kind(const ProcessSpec* p, ComponentKind k) const;
};

/// Async runs: the stiff hook spring couples each helicopter and the cable both ways at every
/// 1 ms step. In one process the executor steps them back to back; in two, each reads the
/// other's latest sample over DDS in real time, and a process that falls behind (a loaded
/// machine) breaks the coupling (hook forces many times the load's weight). A warning naming
/// the split for a deployment that places a helicopter and the cable in different processes,
/// else empty. (Lock-step runs exchange frames per step and may split them freely.)
std::string async_hook_coupling_warning(const Deployment& d);

/// Loads and checks a deployment: unknown keys, duplicate names, a component placed in no or
/// two processes, an unknown vendor, a "local" vendor split over several processes; with hosts,
/// a bad or duplicate interface address, a peer that is neither a host nor an address, two hosts
/// of which neither names the other as a peer, a process on no or an unknown host — each an
/// error naming the file and the JSON path.
Deployment load_deployment(const std::string& path);
Deployment parse_deployment(const nlohmann::json& j, const std::string& file);

/// The one vendor resolution of every verb: `declared` (a deployment process's vendor; a verb
/// without a deployment passes "default") unless it is "default"; else `dds_flag` (--dds); else
/// TANDEM_DDS; else default_vendor(). An unknown vendor, or one not compiled into this build, is
/// an error naming `where`.
transport::Vendor resolve_vendor(const std::string& declared, const std::optional<std::string>& dds_flag,
                                 const std::string& where);

/// The build's default vendor: Cyclone DDS when compiled in (lower latency on loopback,
/// dds-runtime.md A.4), else Fast DDS, else local.
transport::Vendor default_vendor();

}  // namespace tandem::app
