#include "deployment.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "tandem/common/json_reader.hpp"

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

const ProcessSpec& Deployment::run_owner() const {
  const std::string& first = components.front().name;
  for (const auto& p : processes)
    if (std::find(p.components.begin(), p.components.end(), first) != p.components.end()) return p;
  throw ConfigError(file + ": component '" + first + "' is in no process");
}

transport::Vendor default_vendor() {
  const auto v = transport::available_vendors();
  if (std::find(v.begin(), v.end(), transport::Vendor::CycloneDds) != v.end()) return transport::Vendor::CycloneDds;
  if (std::find(v.begin(), v.end(), transport::Vendor::FastDds) != v.end()) return transport::Vendor::FastDds;
  return transport::Vendor::Local;
}

transport::Vendor resolve_vendor(const std::string& name, const std::string& where) {
  if (name == "default") return transport::vendor_from_env(default_vendor());
  const auto v = transport::parse_vendor(name);
  if (!v) throw ConfigError(where + ": unknown vendor '" + name + "' (fastdds, cyclonedds, local, default)");
  const auto avail = transport::available_vendors();
  if (std::find(avail.begin(), avail.end(), *v) == avail.end())
    throw ConfigError(where + ": vendor '" + name + "' is not compiled into this build");
  return *v;
}

static transport::NetworkConfig parse_network(JsonReader r) {
  transport::NetworkConfig n;
  n.interface_address = r.string("interface");
  n.peers = r.strings("peers");
  n.multicast_on_interface = r.boolean("multicast", n.multicast_on_interface);
  r.done();
  return n;
}

Deployment parse_deployment(const nlohmann::json& j, const std::string& file) {
  JsonReader r(j, file);
  Deployment d;
  d.file = file;
  d.name = r.string("name");
  d.domain_id = static_cast<uint32_t>(r.integer_in("domain_id", 0, 232));
  r.string("description", "");
  std::set<std::string> names;
  auto comps = r.child("components");
  for (std::size_t i = 0; i < comps.array_size(); ++i) {
    auto c = comps.element(i);
    ComponentSpec s;
    s.component_id = static_cast<uint32_t>(i + 1);
    s.name = c.string("name");
    s.kind = c.string("kind");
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
    if (p.has("network")) s.network = parse_network(p.child("network"));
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
  const bool local_used = std::any_of(d.processes.begin(), d.processes.end(), [](const auto& p) { return p.vendor == "local"; });
  if (local_used && d.processes.size() > 1)
    procs.fail("vendor 'local' is in-process only: a deployment using it must have exactly one process");
  r.done();
  return d;
}

Deployment load_deployment(const std::string& path) { return parse_deployment(config::read_json_file(path), path); }

}  // namespace tandem::app
