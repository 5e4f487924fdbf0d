// The bus self-check: publishes every topic of the topic table over each available vendor
// (writer and reader in two participants of the same vendor) and across vendors (Fast DDS ->
// Cyclone and back), on loopback, with each topic's QoS profile of the chosen run mode, and
// reports what arrived per topic. A topic passes when exactly the samples sent arrived, each
// bit-equal to what was sent. tandem_bus_check prints the report; the main executable exposes
// it as a subcommand.
//
// Consumes: SelfCheckOptions (vendors, domain, mode, files). Produces: SelfCheckReport.
#pragma once
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tandem/transport/topics.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"

namespace tandem::transport {

struct SelfCheckOptions {
  std::vector<Vendor> vendors;  // empty = available_vendors()
  bool cross_vendor = true;     // also every ordered pair of different DDS vendors
  uint32_t domain_id = 0;
  RunMode mode = RunMode::Lockstep;
  std::size_t samples_per_topic = 4;  // capped per topic by what its profile guarantees
  std::size_t instances = 2;          // keyed topics: instances per topic
  std::chrono::milliseconds timeout{20000};  // per vendor pair: matching plus delivery
  uint64_t seed = 1;
  std::optional<std::string> qos_file;     // default: the embedded qos/profiles.xml
  std::optional<std::string> topics_file;  // default: the embedded idl/topics.json
};

struct SelfCheckRow {
  Vendor writer = Vendor::Local;
  Vendor reader = Vendor::Local;
  std::string topic;
  std::string profile;
  std::size_t sent = 0;
  std::size_t received = 0;
  std::size_t valid = 0;
  bool matched = false;
  std::string error;  // empty when ok
  bool ok() const { return error.empty() && matched && valid == sent && received == sent; }
};

struct SelfCheckReport {
  RunMode mode = RunMode::Lockstep;
  uint32_t domain_id = 0;
  std::vector<Vendor> vendors;
  std::vector<SelfCheckRow> rows;
  double wall_seconds = 0;
  bool ok() const;
  /// A table, one line per (writer, reader, topic), and a summary line.
  std::string to_text() const;
};

/// Runs the check. Throws TransportError only for bad options or files; delivery failures
/// are rows of the report.
SelfCheckReport run_bus_selfcheck(const SelfCheckOptions& options);

}  // namespace tandem::transport
