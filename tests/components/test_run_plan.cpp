// The run plan and the run options' argv codec, without DDS: what `tandem run` hosts and does
// at the end, what `tandem launch` starts, and that a child's command line parses back to the
// options it was written from.
#include <gtest/gtest.h>

#include <cstdlib>

#include "deployment.hpp"
#include "run_options.hpp"
#include "run_plan.hpp"
#include "tandem/app/builtin_components.hpp"
#include "tandem/recorder/raw_recorder.hpp"
#include "tandem/recorder/recorder_component.hpp"
#include "tandem/common/digest.hpp"
#include "tandem/scenario/scenario.hpp"

namespace {

using namespace tandem::app;
namespace fs = std::filesystem;

const std::string kSrc = std::getenv("TANDEM_SOURCE_DIR") ? std::getenv("TANDEM_SOURCE_DIR") : ".";

RunArgs args(const std::string& deploy) {
  register_builtin_components();
  RunArgs a;
  a.scenario_path = kSrc + "/scenarios/figure-eight.json";
  a.deploy_path = kSrc + "/deploy/" + deploy;
  a.dds = "local";
  a.runs_dir = "/tmp/plan-runs";
  return a;
}

tandem::scenario::Scenario scenario_of(const RunArgs& a) {
  return tandem::scenario::load_scenario(a.scenario_path, a.overrides, a.duration_s);
}

const QosSource kQos{"qos/test.xml", "<profiles/>"};

}  // namespace

TEST(RunPlan, SingleProcessHostsEveryComponentWithItsHostInfo) {
  RunArgs a = args("single-process.json");
  a.record = "";
  const auto s = scenario_of(a);
  const Deployment d = run_deployment(a);
  const RunPlan p = make_run_plan(a, s, d, kQos);
  EXPECT_EQ(p.vendor, tandem::transport::Vendor::Local);
  EXPECT_TRUE(p.owner);
  EXPECT_TRUE(p.whole_run_here);
  EXPECT_EQ(p.run_id, config_run_id(s, d.domain_id));
  EXPECT_EQ(p.run_dir, fs::path("/tmp/plan-runs") / (s.name + "-" + d.name));
  ASSERT_EQ(p.components.size(), d.components.size());  // the recorder was added beside the others
  const HostedComponent& rec = p.components.back();
  EXPECT_EQ(rec.kind, ComponentKind::Recorder);
  EXPECT_EQ(rec.context.settings.at("file"), (p.run_dir / "run.mcap").string());
  const tandem::runtime::HostInfo& h = rec.context.host;
  EXPECT_EQ(h.run_dir, p.run_dir.string());
  EXPECT_EQ(h.vendor, "local");
  EXPECT_EQ(h.deployment, d.name);
  EXPECT_EQ(h.process, p.process.name);
  EXPECT_EQ(h.scenario, s.name);
  EXPECT_EQ(h.run_id, p.run_id);
  EXPECT_EQ(h.qos_file, "qos/test.xml");
  EXPECT_EQ(h.qos_hash, tandem::common::text_hash64("<profiles/>"));
  // Lock-step with digests: one file per hosted component; the duties of a whole run here.
  EXPECT_EQ(p.digest_files.size(), p.components.size());
  EXPECT_EQ(p.digest_files.at(1), p.run_dir / "digests" / (d.components.front().name + ".u64"));
  EXPECT_TRUE(p.report_ignored_live_tracks);
  EXPECT_TRUE(p.write_written_counts);
  EXPECT_FALSE(p.write_async_counts);
  EXPECT_FALSE(p.merge_async_counts);
  EXPECT_TRUE(p.start_warning.empty());
  // Seeds derive from the run seed and the component id: distinct per component.
  EXPECT_NE(p.components[0].context.seed, p.components[1].context.seed);
}

TEST(RunPlan, AsyncProcessOfASplitDeploymentHasItsOwnDuties) {
  RunArgs a = args("per-component.json");
  a.dds = "cyclonedds";
  a.mode = tandem::transport::RunMode::Async;
  a.process = "cable";
  a.digests = true;
  const auto avail = tandem::transport::available_vendors();
  if (std::find(avail.begin(), avail.end(), tandem::transport::Vendor::CycloneDds) == avail.end())
    GTEST_SKIP() << "no Cyclone DDS in this build";
  const auto s = scenario_of(a);
  const Deployment d = run_deployment(a);
  const RunPlan p = make_run_plan(a, s, d, kQos);
  EXPECT_FALSE(p.owner);  // heli1's process owns the run
  EXPECT_FALSE(p.whole_run_here);
  ASSERT_EQ(p.components.size(), 1u);
  EXPECT_EQ(p.components[0].kind, ComponentKind::Cable);
  EXPECT_TRUE(p.digest_files.empty());  // async runs write no per-step digests
  EXPECT_NE(p.start_warning.find("cable (process cable)"), std::string::npos) << p.start_warning;
  EXPECT_TRUE(p.write_async_counts);
  EXPECT_FALSE(p.merge_async_counts);  // the monitor's process merges
  EXPECT_FALSE(p.write_written_counts);  // no recorder in the run
  a.process = "monitor";
  EXPECT_TRUE(make_run_plan(a, s, d, kQos).merge_async_counts);
}

TEST(RunPlan, SeveralProcessesNeedOneNamed) {
  RunArgs a = args("per-component.json");
  const auto s = scenario_of(a);
  try {
    make_run_plan(a, s, run_deployment(a), kQos);
    FAIL() << "a process was chosen";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("--process"), std::string::npos) << e.what();
  }
}

TEST(RunPlan, VendorResolutionOrder) {
  register_builtin_components();
  // The deployment's vendor, unless "default"; then --dds; then TANDEM_DDS; then the default.
  EXPECT_EQ(resolve_vendor("local", std::string("fastdds"), "test"), tandem::transport::Vendor::Local);
  EXPECT_EQ(resolve_vendor("default", std::string("local"), "test"), tandem::transport::Vendor::Local);
  ::setenv("TANDEM_DDS", "local", 1);
  EXPECT_EQ(resolve_vendor("default", std::nullopt, "test"), tandem::transport::Vendor::Local);
  ::unsetenv("TANDEM_DDS");
  EXPECT_EQ(resolve_vendor("default", std::nullopt, "test"), default_vendor());
  try {
    resolve_vendor("default", std::string("opensplice"), "tandem test --dds");
    FAIL() << "an unknown vendor was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("tandem test --dds"), std::string::npos) << e.what();
  }
}

TEST(RunPlan, KindsAreParsedOnceFromTheRegisteredNames) {
  for (ComponentKind k : {ComponentKind::Helicopter, ComponentKind::Cable, ComponentKind::Controller,
                          ComponentKind::Monitor, ComponentKind::Recorder, ComponentKind::TrackPlayer})
    EXPECT_EQ(parse_component_kind(kind_name(k)), k);
  EXPECT_EQ(parse_component_kind("someone_elses"), ComponentKind::Other);
  register_builtin_components();
  for (const auto& kind : tandem::runtime::ComponentRegistry::instance().kinds())
    EXPECT_NE(parse_component_kind(kind), ComponentKind::Other) << kind << " is built in but has no ComponentKind";
}

TEST(LaunchPlan, OneChildPerProcessWithTheRunsOptions) {
  RunArgs a = args("per-component.json");
  a.record = "";
  a.overrides = {"lockstep.coupling=gauss_seidel"};
  a.duration_s = 12.5;
  const auto s = scenario_of(a);
  const Deployment d = run_deployment(a);
  const LaunchPlan l = make_launch_plan(a, s, d, 1234);
  ASSERT_EQ(l.children.size(), d.processes.size());
  EXPECT_EQ(l.run_id, 1234u ^ s.config_hash);  // fresh without --run-id and --host
  EXPECT_TRUE(l.check_recording);
  EXPECT_EQ(l.recording_file, l.run_dir / "run.mcap");
  int progress = 0;
  for (const auto& c : l.children) {
    EXPECT_EQ(c.args.process, c.process);
    EXPECT_EQ(c.args.run_id, l.run_id);
    EXPECT_EQ(c.args.name, l.run_name);
    EXPECT_EQ(c.args.log_prefix, "[" + c.process + "] ");
    EXPECT_EQ(c.args.overrides, a.overrides);
    progress += c.args.progress ? 1 : 0;
    if (c.args.progress) {
      EXPECT_EQ(c.process, "monitor");
    }
  }
  EXPECT_EQ(progress, 1);  // only the monitor's process shows progress
  a.run_id = 77;
  EXPECT_EQ(make_launch_plan(a, s, d, 1234).run_id, 77u);
}

TEST(LaunchPlan, RecordPutsTheRecorderInTheRecorderProcessElseInOneOfItsOwn) {
  RunArgs a = args("per-component.json");
  a.record = "";
  Deployment d = run_deployment(a);
  ASSERT_EQ(d.recorder_process, "monitor");
  EXPECT_EQ(d.processes.size(), 8u);
  EXPECT_EQ(d.process_of("recorder").name, "monitor");
  EXPECT_EQ(d.process("monitor").components, (std::vector<std::string>{"monitor", "recorder"}));
  d = load_deployment(a.deploy_path);
  d.recorder_process.clear();
  add_recorder(d, "");
  EXPECT_EQ(d.processes.size(), 9u);
  EXPECT_EQ(d.process_of("recorder").name, "recorder");
  EXPECT_EQ(d.process("recorder").components, std::vector<std::string>{"recorder"});
}

TEST(LaunchPlan, HostsNeedAHostArgument) {
  RunArgs a = args("three-hosts.json");
  const auto s = scenario_of(a);
  const Deployment d = run_deployment(a);
  try {
    make_launch_plan(a, s, d, 0);
    FAIL() << "a deployment with hosts was launched without --host";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("--host"), std::string::npos) << e.what();
  }
  a.host = d.hosts.front().name;
  const LaunchPlan l = make_launch_plan(a, s, d, 0);
  EXPECT_EQ(l.run_id, config_run_id(s, d.domain_id));  // every host's launcher derives the same
  EXPECT_EQ(l.children.size(), d.processes_on(*a.host).size());
  EXPECT_FALSE(l.children.front().args.host);  // a child hosts one process, not a host
}

TEST(RunArgv, RoundTripsEveryOption) {
  RunArgs a = args("per-component.json");
  a.process = "heli1";
  a.dds = "cyclonedds";
  a.domain = 17;
  a.qos_path = kSrc + "/qos/profiles.xml";
  a.mode = tandem::transport::RunMode::Async;
  a.duration_s = 1.0 / 3.0;  // not exact in six decimals
  a.realtime_factor = 0.7;
  a.name = "a name with spaces";
  a.run_id = 0xfedcba9876543210ull;
  a.overrides = {"payload.mass_kg=3", "wind.constant_v_world_m_s=[1,2,3]"};
  a.progress = false;
  a.digests = false;
  a.log_prefix = "[heli1] ";
  a.secure_dir = kSrc + "/deploy";
  for (const std::optional<std::string>& record : {std::optional<std::string>(), std::optional<std::string>(""),
                                                   std::optional<std::string>("/tmp/x.mcap")}) {
    a.record = record;
    EXPECT_EQ(parse_run_argv(run_argv(a)), a) << "record " << record.value_or("(none)");
  }
  // The defaults round-trip too (no optional set).
  const RunArgs b = args("single-process.json");
  EXPECT_EQ(parse_run_argv(run_argv(b)), b);
}

TEST(RecordingCheck, ALockstepDifferenceFailsTheRunAnAsyncOneIsReported) {
  const tandem::recorder::TopicKeyCounts written = {{{"tandem/vehicle_state", "1"}, 10}, {{"tandem/vehicle_state", "2"}, 10}};
  tandem::recorder::TopicKeyCounts recorded = written;
  const std::vector<std::string> topics = {"tandem/vehicle_state"};
  for (auto mode : {tandem::transport::RunMode::Lockstep, tandem::transport::RunMode::Async}) {
    const auto complete = tandem::recorder::check_recording_counts(written, recorded, topics, mode);
    EXPECT_FALSE(complete.failure);
    ASSERT_EQ(complete.log.size(), 1u);
    EXPECT_EQ(complete.log[0].rfind("recording complete", 0), 0u) << complete.log[0];
  }
  recorded[{"tandem/vehicle_state", "2"}] = 7;
  const auto lockstep =
      tandem::recorder::check_recording_counts(written, recorded, topics, tandem::transport::RunMode::Lockstep);
  ASSERT_TRUE(lockstep.failure);
  ASSERT_FALSE(lockstep.log.empty());
  EXPECT_EQ(lockstep.log[0].rfind("RECORDING INCOMPLETE: ", 0), 0u) << lockstep.log[0];
  const auto async = tandem::recorder::check_recording_counts(written, recorded, topics, tandem::transport::RunMode::Async);
  EXPECT_FALSE(async.failure);
  EXPECT_NE(async.log.back().find("17 of the 20 samples"), std::string::npos) << async.log.back();
}

TEST(RecordingCheck, WrittenCountsAreKeyedAsTheRecordingKeysThem) {
  const tandem::runtime::WrittenCounts w = {{{"tandem/vehicle_state", 1}, 3}, {{"tandem/reference", 0}, 2}};
  const tandem::recorder::TopicKeyCounts c = tandem::recorder::topic_key_counts(w);
  EXPECT_EQ(c.at({"tandem/vehicle_state", tandem::recorder::key_text(true, 1)}), 3u);
  EXPECT_EQ(c.at({"tandem/reference", tandem::recorder::key_text(false, 0)}), 2u);
}
