#include "deployment.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "tandem/common/json_reader.hpp"
#include "tandem/transport/net_address.hpp"
#include "tandem/transport/vendor.hpp"

namespace tandem::app {

using config::ConfigError;
using config::JsonReader;

const ComponentSpec& Deployment::component(const std::string& n) const {
  for (const auto& c : components)
    if (c.name == n) return c;
  throw ConfigError(file + ": no component named '" + n + "'");
}

const ProcessSpec& Deployment::process(const std::string& n) const {
  for (const auto& p : processes)
    if (p.name == n) return p;
  std::string known;
  for (const auto& p : processes) known += (known.empty() ? "" : ", ") + p.name;
  throw ConfigError(file + ": no process named '" + n + "' (processes: " + known + ")");
}

std::vector<runtime::RosterMember> Deployment::roster() const {
  std::vector<runtime::RosterMember> r;
  for (const auto& c : components) r.push_back({c.component_id, c.name, c.kind});
  return r;
}

const ProcessSpec& Deployment::process_of(const std::string& component) const {
  for (const auto& p : processes)
    if (std::find(p.components.begin(), p.components.end(), component) != p.components.end()) return p;
  throw ConfigError(file + ": component '" + component + "' is in no process");
}

const ProcessSpec& Deployment::run_owner() const { return process_of(components.front().name); }

bool Deployment::has_kind(const ProcessSpec* p, ComponentKind k) const {
  for (const auto& c : components)
    if (c.kind_id == k && (!p || process_of(c.name).name == p->name)) return true;
  return false;
}

namespace {
constexpr std::pair<ComponentKind, const char*> kKindNames[] = {
    {ComponentKind::Helicopter, "helicopter"},   {ComponentKind::KinematicVehicle, "kinematic_vehicle"},
    {ComponentKind::Cable, "cable"},             {ComponentKind::Controller, "controller"},
    {ComponentKind::Mission, "mission"},         {ComponentKind::Obstacles, "obstacles"},
    {ComponentKind::TrackPlayer, "track_player"}, {ComponentKind::Wind, "wind"},
    {ComponentKind::Monitor, "monitor"},         {ComponentKind::Recorder, "recorder"},
    {ComponentKind::Ros2Bridge, "ros2_bridge"},
};
}  // namespace

const char* kind_name(ComponentKind k) {
  for (const auto& [kind, name] : kKindNames)
    if (kind == k) return name;
  return "";
}

ComponentKind parse_component_kind(const std::string& name) {
  for (const auto& [kind, n] : kKindNames)
    if (name == n) return kind;
  return ComponentKind::Other;
}

std::string async_hook_coupling_warning(const Deployment& d) {
  const auto process_of = [&d](const std::string& component) { return d.process_of(component).name; };
  std::string split;
  for (const auto& cable : d.components) {
    if (cable.kind_id != ComponentKind::Cable) continue;
    for (const auto& heli : d.components)
      if (heli.kind_id == ComponentKind::Helicopter && process_of(heli.name) != process_of(cable.name))
        split += (split.empty() ? "" : ", ") + heli.name + " (process " + process_of(heli.name) + ") and " +
                 cable.name + " (process " + process_of(cable.name) + ")";
  }
  if (split.empty()) return {};
  return d.file + ": an async run couples " + split + " across processes through the stiff hook spring at 1 kHz "
         "in real time: a process that falls behind breaks the coupling (on a loaded machine, hook forces many "
         "times the load's weight). Keep the helicopters and the cable in one process for async runs "
         "(deploy/physics-process.json)";
}

transport::Vendor default_vendor() {
  const auto v = transport::available_vendors();
  if (std::find(v.begin(), v.end(), transport::Vendor::CycloneDds) != v.end()) return transport::Vendor::CycloneDds;
  if (std::find(v.begin(), v.end(), transport::Vendor::FastDds) != v.end()) return transport::Vendor::FastDds;
  return transport::Vendor::Local;
}

transport::Vendor resolve_vendor(const std::string& declared, const std::optional<std::string>& dds_flag,
                                 const std::string& where) {
  const std::string name = declared == "default" && dds_flag ? *dds_flag : declared;
  if (name == "default") return transport::vendor_from_env(default_vendor());
  const auto v = transport::parse_vendor(name);
  if (!v) throw ConfigError(where + ": unknown vendor '" + name + "' (fastdds, cyclonedds, local, default)");
  const auto avail = transport::available_vendors();
  if (std::find(avail.begin(), avail.end(), *v) == avail.end())
    throw ConfigError(where + ": vendor '" + name + "' is not compiled into this build");
  return *v;
}

const HostSpec& Deployment::host(const std::string& n) const {
  for (const auto& h : hosts)
    if (h.name == n) return h;
  if (hosts.empty()) throw ConfigError(file + ": names no hosts (it has no \"network\" block), so there is no host '" + n + "'");
  std::string known;
  for (const auto& h : hosts) known += (known.empty() ? "" : ", ") + h.name;
  throw ConfigError(file + ": no host named '" + n + "' (hosts: " + known + ")");
}

std::vector<const ProcessSpec*> Deployment::processes_on(const std::string& h) const {
  std::vector<const ProcessSpec*> out;
  for (const auto& p : processes)
    if (h.empty() || p.host == h) out.push_back(&p);
  return out;
}

namespace {

// A host's interface must be one unicast IPv4 address: both vendors are pinned to it.
void check_host_address(JsonReader& r, const std::string& key, const std::string& a) {
  if (!transport::is_ipv4_literal(a)) r.fail_key(key, "'" + a + "' is not an IPv4 address (like 10.0.0.1)");
  const uint32_t first = static_cast<uint32_t>(std::stoul(a.substr(0, a.find('.'))));
  if (a == "0.0.0.0" || a == "255.255.255.255" || (first >= 224 && first <= 239))
    r.fail_key(key, "'" + a + "' is not a unicast host address");
}

// "network": {"multicast": false, "hosts": [{"name", "interface", "peers": [host or address]}]}.
// Each host's participants get its own address as the first peer (the other processes on the
// same machine) and then its peers' addresses, names resolved.
std::vector<HostSpec> parse_hosts(JsonReader net) {
  const bool multicast = net.boolean("multicast", false);
  std::vector<HostSpec> hosts;
  auto list = net.child("hosts");
  if (list.array_size() == 0) list.fail("a network block needs at least one host");
  std::map<std::string, std::string> address_of;  // host name -> address
  std::map<std::string, std::string> host_at;     // address -> host name
  for (std::size_t i = 0; i < list.array_size(); ++i) {
    auto h = list.element(i);
    HostSpec s;
    s.name = h.string("name");
    s.interface_address = h.string("interface");
    s.peers = h.strings("peers");
    h.done();
    if (s.name.empty()) h.fail_key("name", "a host needs a name");
    if (address_of.count(s.name)) h.fail_key("name", "duplicate host name '" + s.name + "'");
    check_host_address(h, "interface", s.interface_address);
    if (host_at.count(s.interface_address))
      h.fail_key("interface", "address " + s.interface_address + " is already host '" + host_at[s.interface_address] + "'");
    address_of[s.name] = s.interface_address;
    host_at[s.interface_address] = s.name;
    hosts.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < hosts.size(); ++i) {
    HostSpec& s = hosts[i];
    auto h = list.element(i);
    s.network.interface_address = s.interface_address;
    s.network.multicast_on_interface = multicast;
    // Named hosts talk through their interfaces: no same-host shared memory, even between two
    // of them on one machine (a test's namespace hosts share /dev/shm).
    s.network.same_host_shared_memory = false;
    s.network.peers = {s.interface_address};
    for (std::size_t k = 0; k < s.peers.size(); ++k) {
      const std::string& p = s.peers[k];
      const std::string key = "peers[" + std::to_string(k) + "]";
      std::string address = p;
      if (address_of.count(p)) {
        address = address_of[p];
      } else if (!transport::is_ipv4_literal(p)) {
        h.fail_key(key, "'" + p + "' is neither a host of this deployment nor an IPv4 address");
      } else {
        check_host_address(h, key, p);
      }
      if (std::find(s.network.peers.begin(), s.network.peers.end(), address) == s.network.peers.end())
        s.network.peers.push_back(address);
    }
  }
  // Unicast discovery needs, for every pair of hosts, one that sends to the other: the other
  // answers the announcement it receives. With neither, they never meet.
  auto lists = [](const HostSpec& a, const HostSpec& b) {
    return std::find(a.network.peers.begin(), a.network.peers.end(), b.interface_address) != a.network.peers.end();
  };
  if (!multicast)
    for (std::size_t i = 0; i < hosts.size(); ++i)
      for (std::size_t k = i + 1; k < hosts.size(); ++k)
        if (!lists(hosts[i], hosts[k]) && !lists(hosts[k], hosts[i]))
          list.fail("hosts '" + hosts[i].name + "' and '" + hosts[k].name +
                    "' would never discover each other: neither names the other in its peers");
  return hosts;
}

}  // namespace

Deployment parse_deployment(const nlohmann::json& j, const std::string& file) {
  JsonReader r(j, file);
  Deployment d;
  d.file = file;
  d.name = r.string("name");
  d.domain_id = static_cast<uint32_t>(r.integer_in("domain_id", 0, 232));
  r.string("description", "");
  if (r.has("network")) d.hosts = parse_hosts(r.child("network"));
  std::set<std::string> names;
  auto comps = r.child("components");
  for (std::size_t i = 0; i < comps.array_size(); ++i) {
    auto c = comps.element(i);
    ComponentSpec s;
    s.component_id = static_cast<uint32_t>(i + 1);
    s.name = c.string("name");
    s.kind = c.string("kind");
    s.kind_id = parse_component_kind(s.kind);
    if (c.has("settings")) {
      s.settings = c.raw("settings");
      if (!s.settings.is_object()) c.fail_key("settings", "expected an object");
    }
    c.done();
    if (!runtime::ComponentRegistry::instance().has(s.kind)) {
      std::string known;
      for (const auto& k : runtime::ComponentRegistry::instance().kinds()) known += (known.empty() ? "" : ", ") + k;
      c.fail_key("kind", "unknown component kind '" + s.kind + "' (registered: " + known + ")");
    }
    if (!names.insert(s.name).second) c.fail_key("name", "duplicate component name '" + s.name + "'");
    d.components.push_back(std::move(s));
  }
  if (d.components.empty()) comps.fail("a deployment needs at least one component");
  std::map<std::string, std::string> placed;  // component -> process
  std::set<std::string> pnames;
  auto procs = r.child("processes");
  for (std::size_t i = 0; i < procs.array_size(); ++i) {
    auto p = procs.element(i);
    ProcessSpec s;
    s.name = p.string("name");
    s.vendor = p.string("vendor");
    s.components = p.strings("components");
    if (!d.hosts.empty()) {
      s.host = p.string("host");
      const auto h = std::find_if(d.hosts.begin(), d.hosts.end(), [&](const HostSpec& x) { return x.name == s.host; });
      if (h == d.hosts.end()) {
        std::string known;
        for (const auto& x : d.hosts) known += (known.empty() ? "" : ", ") + x.name;
        p.fail_key("host", "names no host '" + s.host + "' of $.network.hosts (hosts: " + known + ")");
      }
      s.network = h->network;
    } else if (p.has("host")) {
      p.fail_key("host", "the deployment has no \"network\" block naming its hosts");
    }
    p.done();
    if (!pnames.insert(s.name).second) p.fail_key("name", "duplicate process name '" + s.name + "'");
    if (s.vendor != "default" && !transport::parse_vendor(s.vendor))
      p.fail_key("vendor", "unknown vendor '" + s.vendor + "' (fastdds, cyclonedds, local, default)");
    for (const auto& c : s.components) {
      if (!names.count(c)) p.fail_key("components", "names no component '" + c + "'");
      if (!placed.emplace(c, s.name).second)
        p.fail_key("components", "component '" + c + "' is already placed in process '" + placed[c] + "'");
    }
    d.processes.push_back(std::move(s));
  }
  for (const auto& c : d.components)
    if (!placed.count(c.name)) procs.fail("component '" + c.name + "' is placed in no process");
  if (r.has("recorder_process")) {
    d.recorder_process = r.string("recorder_process");
    if (!pnames.count(d.recorder_process)) {
      std::string known;
      for (const auto& p : d.processes) known += (known.empty() ? "" : ", ") + p.name;
      r.fail_key("recorder_process", "names no process '" + d.recorder_process + "' (processes: " + known + ")");
    }
  }
  const bool local_used = std::any_of(d.processes.begin(), d.processes.end(), [](const auto& p) { return p.vendor == "local"; });
  if (local_used && d.processes.size() > 1)
    procs.fail("vendor 'local' is in-process only: a deployment using it must have exactly one process");
  r.done();
  return d;
}

Deployment load_deployment(const std::string& path) { return parse_deployment(config::read_json_file(path), path); }

}  // namespace tandem::app
