// `tandem record`: records whatever is on a domain into an MCAP file, standalone (no roster,
// no flow control: a recorder that must not miss a lock-step frame is the recorder component,
// `tandem run/launch --record`). SIGINT and SIGTERM end the file cleanly, as does --duration-s.
// --ros2 writes ROS 2's form (ros2msg schemas, /tandem/... channels; docs/ros2.md).
// `tandem record recover FILE` finalizes a file a killed recorder left behind. `--secure DIR`
// records a secured run as the recorder identity of DIR (reads every topic, writes none).
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "deployment.hpp"
#include "security_plan.hpp"
#include "tandem/recorder/raw_recorder.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/vendor.hpp"
#include "verb.hpp"

namespace tandem::app {

namespace {

volatile sig_atomic_t g_record_stop = 0;
void on_record_signal(int sig) { g_record_stop = sig; }

struct RecordArgs {
  std::string output = "recording.mcap";
  std::optional<std::string> dds;
  uint32_t domain = 0;
  std::string mode = "lockstep";
  std::vector<std::string> topics;
  std::string compression = "zstd";
  std::optional<double> duration_s;
  std::optional<std::string> qos_path;
  std::optional<std::string> secure_dir;  // DDS Security: record as tandem-recorder of this directory
  bool ros2 = false;                      // ROS 2's form: ros2msg schemas, ROS 2 channel names
  // recover
  std::string recover_input, recover_output;
};

int record(const RecordArgs& a) {
  const transport::Vendor vendor = resolve_vendor("default", a.dds, "tandem record --dds");
  const transport::QosProfiles profiles = transport::load_qos_or_default(a.qos_path);
  const transport::TopicTable& table = transport::default_topic_table();
  recorder::RecorderConfig cfg;
  cfg.path = a.output;
  cfg.writer.compression = *recorder::parse_compression(a.compression);
  cfg.writer.writer_queue_bytes = 64u << 20;  // compression and writes off the taking thread
  cfg.mode = *transport::parse_run_mode(a.mode);
  cfg.topics = a.topics;
  cfg.vendor = vendor;
  cfg.domain_id = a.domain;
  cfg.ros2 = a.ros2;
  cfg.metadata["standalone"] = "true";
  cfg.metadata["dds_version"] = transport::vendor_version(vendor);
  cfg.extra_metadata.push_back({"qos", {{"file", a.qos_path.value_or("qos/profiles.xml (embedded)")}}});

  transport::ParticipantOptions po;
  po.vendor = vendor;
  po.domain_id = a.domain;
  po.name = "tandem-record";
  if (a.secure_dir) {
    po.security = recorder_security(*a.secure_dir, vendor);
    po.name = "tandem-recorder";  // the identity's CN
  }
  auto participant = transport::make_participant(po);
  recorder::RawRecorder rec(cfg, table, profiles);
  std::vector<std::unique_ptr<transport::ErasedReader>> readers;
  for (const auto& t : rec.topics()) {
    // The file should hold every sample, also of the topics whose profile keeps only the latest
    // (async State, Progress): the readers run deep and without lifespan.
    transport::QosProfile q = transport::recording_reader_qos(table.qos(t.info->name, cfg.mode, profiles),
                                                              recorder::recording_depth(t.info->name));
    q.partitions = t.info->reader_partitions();  // every vehicle's partition (idl/topics.json)
    readers.push_back(participant->create_reader_erased(t.info->spec(), t.ops, q));
  }
  struct sigaction sa {};
  sa.sa_handler = on_record_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  std::cerr << "record: " << transport::to_string(vendor) << " domain " << a.domain << ", " << readers.size()
            << " topics -> " << rec.recording().writer().active_path() << " (SIGINT/SIGTERM to stop)\n";
  const auto t0 = std::chrono::steady_clock::now();
  const auto until = a.duration_s ? t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(*a.duration_s))
                                  : std::chrono::steady_clock::time_point::max();
  while (!g_record_stop && std::chrono::steady_clock::now() < until) {
    const uint64_t gen = participant->notifier().generation();
    for (std::size_t i = 0; i < readers.size(); ++i)
      readers[i]->take_raw([&](const transport::RawSample& raw) { rec.on_sample(i, raw, recorder::mono_now_ns()); }, SIZE_MAX);
    rec.tick(recorder::mono_now_ns());
    participant->notifier().wait_for(gen, std::chrono::milliseconds(100));
  }
  for (std::size_t i = 0; i < readers.size(); ++i)
    readers[i]->take_raw([&](const transport::RawSample& raw) { rec.on_sample(i, raw, recorder::mono_now_ns()); }, SIZE_MAX);
  rec.close({{"end_time_ns", std::to_string(recorder::real_now_ns())},
             {"stopped_by", g_record_stop ? std::string(strsignal(g_record_stop)) : std::string("duration")}});
  std::cerr << "record: " << rec.recording().messages() << " messages, " << std::filesystem::file_size(a.output)
            << " bytes: " << a.output << "\n";
  return 0;
}

}  // namespace

Verb add_record_verb(CLI::App& app) {
  auto a = std::make_shared<RecordArgs>();
  auto* cmd = app.add_subcommand("record", "record a DDS domain's tandem topics into an MCAP file (until SIGINT/SIGTERM or --duration-s)");
  cmd->add_option("-o,--output", a->output, "the .mcap file (written as FILE.active until closed)");
  cmd->add_option("--dds", a->dds, "fastdds or cyclonedds (default: $TANDEM_DDS, else cyclonedds)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds", "local"}));
  cmd->add_option("--domain", a->domain, "DDS domain id")->check(CLI::Range(0, 232));
  cmd->add_option("--mode", a->mode, "lockstep (log time = step x 1 ms) or async (log time = reception time); "
                                     "also picks the QoS profiles")
      ->check(CLI::IsMember({"lockstep", "async"}));
  cmd->add_option("--topics", a->topics, "record only these topics (default: all of idl/topics.json)")->delimiter(',');
  cmd->add_option("--compression", a->compression, "zstd, lz4 or none")->check(CLI::IsMember({"zstd", "lz4", "none"}));
  cmd->add_option("--duration-s", a->duration_s, "stop after this many wall-clock seconds")->check(CLI::PositiveNumber);
  cmd->add_option("--qos", a->qos_path, "QoS profile file (default: the embedded qos/profiles.xml)")->check(CLI::ExistingFile);
  cmd->add_option("--secure", a->secure_dir,
                  "DDS Security: record a secured run with the recorder identity (tandem-recorder) of this "
                  "`tandem security init` directory");
  cmd->add_flag("--ros2", a->ros2,
                "ROS 2's form: ros2msg schemas (tandem_msgs/msg/...) and ROS 2 channel names (/tandem/vehicle_1/state, "
                "one per key), so ROS 2 tools read the file as a bag of tandem_msgs (docs/ros2.md)");
  auto* rec = cmd->add_subcommand("recover", "finalize a file left by a killed recorder (FILE.mcap.active): keeps every complete chunk");
  rec->add_option("FILE", a->recover_input, "the unfinished file")->required();
  rec->add_option("-o,--output", a->recover_output, "output (default: FILE without .active, or FILE.recovered.mcap)");
  return {cmd, [a, rec] {
            try {
              if (rec->parsed()) {
                const recorder::RecoverResult r = recorder::recover(a->recover_input, a->recover_output);
                std::cerr << "recover: " << r.messages << " messages in " << r.chunks << " chunks written to "
                          << r.output_path << "; " << r.bytes_discarded << " bytes after the last complete chunk discarded\n";
                return 0;
              }
              return record(*a);
            } catch (const std::exception& e) {
              std::cerr << "record: error: " << e.what() << "\n";
              return 1;
            }
          }};
}

}  // namespace tandem::app
