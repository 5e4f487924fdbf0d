// tandem_bus_check: publishes every topic over each available vendor and across vendors on
// loopback, and prints what arrived per topic (run_bus_selfcheck, selfcheck.hpp).
// Exit 0 when every topic arrived exactly, 1 otherwise, 2 on bad options.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "tandem/transport/selfcheck.hpp"
#include "tandem/transport/vendor.hpp"

int main(int argc, char** argv) {
  using namespace tandem::transport;
  SelfCheckOptions o;
  std::vector<std::string> vendors;
  std::string mode = "lockstep";
  int timeout_s = 20;
  bool no_cross = false;
  CLI::App app{"tandem_bus_check: publish every topic over every vendor and report what arrived"};
  app.add_option("--dds", vendors, "vendors to check (default: all compiled in)")->delimiter(',');
  app.add_option("--mode", mode, "QoS library: lockstep or async")->check(CLI::IsMember({"lockstep", "async"}));
  app.add_option("--domain", o.domain_id, "DDS domain id (default 0)");
  app.add_option("--count", o.samples_per_topic, "samples per topic (capped by each profile's depth)");
  app.add_option("--seed", o.seed, "sample stream seed");
  app.add_option("--timeout-s", timeout_s, "per vendor pair (default 20)");
  app.add_option("--qos", o.qos_file, "QoS profile file (default: the embedded qos/profiles.xml)");
  app.add_option("--topics", o.topics_file, "topic table (default: the embedded idl/topics.json)");
  app.add_flag("--no-cross", no_cross, "skip the cross-vendor pairs");
  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& v : vendors) {
      const auto parsed = parse_vendor(v);
      if (!parsed) throw TransportError("--dds: '" + v + "' names no vendor (local, fastdds, cyclonedds)");
      o.vendors.push_back(*parsed);
    }
    o.mode = *parse_run_mode(mode);
    o.timeout = std::chrono::seconds(timeout_s);
    o.cross_vendor = !no_cross;
    const SelfCheckReport report = run_bus_selfcheck(o);
    std::fputs(report.to_text().c_str(), stdout);
    return report.ok() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tandem_bus_check: %s\n", e.what());
    return 2;
  }
}
