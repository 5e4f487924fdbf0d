#include "run_plan.hpp"

#include <fstream>
#include <iterator>

#include "tandem/common/json_reader.hpp"
#include "tandem/common/digest.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/vendor.hpp"

namespace tandem::app {

namespace fs = std::filesystem;
using scenario::Scenario;

namespace {

std::string run_name(const RunArgs& a, const Scenario& s, const Deployment& d) {
  return a.name ? *a.name : s.name + "-" + d.name;
}

const ProcessSpec& chosen_process(const RunArgs& a, const Deployment& d) {
  if (a.process) return d.process(*a.process);
  if (d.processes.size() == 1) return d.processes.front();
  throw config::ConfigError(d.file + ": has " + std::to_string(d.processes.size()) +
                            " processes: name one with --process, or start them all with tandem launch");
}

fs::path recording_file(const RunArgs& a, const fs::path& run_dir) {
  return !a.record || a.record->empty() ? run_dir / "run.mcap" : fs::path(*a.record);
}

runtime::HostInfo host_info(const Scenario& s, const Deployment& d, const QosSource& qos,
                            const RunPlan& p) {
  runtime::HostInfo h;
  h.run_dir = p.run_dir.string();
  h.vendor = transport::to_string(p.vendor);
  h.vendor_version = transport::vendor_version(p.vendor);
  h.domain_id = p.domain_id;
  h.deployment = d.name;
  h.deployment_file = d.file;
  h.process = p.process.name;
  h.scenario = s.name;
  h.scenario_file = s.file;
  h.run_id = p.run_id;
  h.qos_file = qos.file;
  h.qos_hash = common::text_hash64(qos.text);
  return h;
}

HostedComponent hosted(const ComponentSpec& c, const RunArgs& a, const Scenario& s, const Deployment& d,
                       const runtime::HostInfo& host, transport::RunMode mode) {
  HostedComponent h;
  h.member = {c.component_id, c.name, c.kind};
  h.kind = c.kind_id;
  runtime::ComponentContext& ctx = h.context;
  ctx.name = c.name;
  ctx.kind = c.kind;
  ctx.component_id = c.component_id;
  ctx.scenario = s.effective;
  ctx.settings = c.settings;
  if (c.kind_id == ComponentKind::TrackPlayer && a.track_file) ctx.settings["file"] = *a.track_file;
  if (c.kind_id == ComponentKind::Recorder && a.record) ctx.settings["file"] = recording_file(a, host.run_dir).string();
  ctx.roster = d.roster();
  ctx.mode = mode;
  ctx.seed = common::Digest().u64(s.seed).u64(c.component_id).value();
  ctx.host = host;
  return h;
}

}  // namespace

QosSource read_qos_source(const std::optional<std::string>& path) {
  if (!path) return {"qos/profiles.xml (embedded)", std::string(transport::embedded_qos_xml())};
  std::ifstream f(*path);
  if (!f) throw config::ConfigError(*path + ": cannot open the QoS file");
  return {*path, std::string(std::istreambuf_iterator<char>(f), {})};
}

uint64_t config_run_id(const Scenario& s, uint32_t domain) { return s.config_hash ^ static_cast<uint64_t>(domain); }

void add_recorder(Deployment& d, const std::string& file) {
  ComponentSpec c;
  c.component_id = static_cast<uint32_t>(d.components.size() + 1);
  c.name = "recorder";
  c.kind = kind_name(ComponentKind::Recorder);
  c.kind_id = ComponentKind::Recorder;
  if (!file.empty()) c.settings["file"] = file;
  for (const auto& existing : d.components)
    if (existing.name == c.name) throw config::ConfigError(d.file + ": already has a component named 'recorder'");
  d.components.push_back(c);
  if (!d.recorder_process.empty()) {
    for (auto& p : d.processes)
      if (p.name == d.recorder_process) p.components.push_back(c.name);
  } else if (d.processes.size() == 1) {
    d.processes.front().components.push_back(c.name);
  } else {
    ProcessSpec p;
    p.name = "recorder";
    p.vendor = "default";
    p.components = {c.name};
    d.processes.push_back(p);
  }
}

Deployment run_deployment(const RunArgs& a) {
  Deployment d = load_deployment(a.deploy_path);
  if (a.record) add_recorder(d, *a.record);
  return d;
}

RunPlan make_run_plan(const RunArgs& a, const Scenario& s, const Deployment& d, const QosSource& qos) {
  RunPlan p;
  p.process = chosen_process(a, d);
  p.vendor = resolve_vendor(p.process.vendor, a.dds, d.file + ": process " + p.process.name);
  p.domain_id = a.domain.value_or(d.domain_id);
  p.mode = a.mode;
  p.run_id = a.run_id.value_or(config_run_id(s, p.domain_id));
  p.run_name = run_name(a, s, d);
  p.run_dir = fs::path(a.runs_dir) / p.run_name;
  p.owner = d.run_owner().name == p.process.name;
  p.whole_run_here = d.processes.size() == 1;
  p.roster = d.roster();
  p.steps = s.steps;
  p.window_steps = s.window_steps;
  p.progress_every_steps = s.progress_every_steps;
  p.realtime_factor = a.realtime_factor;

  const runtime::HostInfo host = host_info(s, d, qos, p);
  for (const auto& cname : p.process.components) p.components.push_back(hosted(d.component(cname), a, s, d, host, p.mode));
  const bool lockstep = p.mode == transport::RunMode::Lockstep;
  if (a.digests && lockstep)
    for (const auto& c : p.components) p.digest_files[c.member.component_id] = p.run_dir / "digests" / (c.member.name + ".u64");

  const ProcessSpec* here = &d.process(p.process.name);
  // Said once per run: by the process that hosts the cable.
  if (!lockstep && d.has_kind(here, ComponentKind::Cable)) p.start_warning = async_hook_coupling_warning(d);
  p.report_ignored_live_tracks = lockstep && d.has_kind(here, ComponentKind::Controller);
  p.write_written_counts = d.has_kind(nullptr, ComponentKind::Recorder);
  p.write_async_counts = !lockstep;
  p.merge_async_counts = !lockstep && d.has_kind(here, ComponentKind::Monitor);
  return p;
}

LaunchPlan make_launch_plan(const RunArgs& a, const Scenario& s, const Deployment& d, int64_t now_realtime_ns) {
  if (!a.host && !d.hosts.empty()) {
    std::string names;
    for (const auto& h : d.hosts) names += (names.empty() ? "" : ", ") + h.name;
    throw config::ConfigError(d.file + ": places its processes on hosts " + names +
                              ": on each host, start that host's processes with --host NAME");
  }
  const std::vector<const ProcessSpec*> procs = d.processes_on(a.host.value_or(""));
  if (procs.empty()) throw config::ConfigError(d.file + ": host '" + a.host.value_or("") + "' has no processes");
  LaunchPlan l;
  l.run_name = run_name(a, s, d);
  l.run_dir = fs::path(a.runs_dir) / l.run_name;
  const uint32_t domain = a.domain.value_or(d.domain_id);
  l.run_id = a.run_id.value_or(a.host ? config_run_id(s, domain)
                                      : static_cast<uint64_t>(now_realtime_ns) ^ s.config_hash);
  // The monitor's process shows progress; the others stay quiet.
  std::string progress_process;
  for (const ProcessSpec* p : procs)
    if (d.has_kind(p, ComponentKind::Monitor)) progress_process = p->name;
  for (const ProcessSpec* p : procs) {
    RunArgs c = a;
    c.host.reset();
    c.track_file.reset();
    c.process = p->name;
    c.name = l.run_name;
    c.run_id = l.run_id;
    c.log_prefix = "[" + p->name + "] ";
    c.progress = a.progress && p->name == progress_process;
    l.children.push_back({p->name, std::move(c)});
  }
  // With a recorder among this host's processes (and every producer here: a recorder of a
  // multi-host run is checked against this host's producers only where all are here).
  bool recorder_here = false;
  for (const ProcessSpec* p : procs) recorder_here = recorder_here || d.has_kind(p, ComponentKind::Recorder);
  l.check_recording = recorder_here && procs.size() == d.processes.size();
  l.recording_file = recording_file(a, l.run_dir);
  return l;
}

}  // namespace tandem::app
