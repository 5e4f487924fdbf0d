// `tandem run|launch ... --view [PORT]`: a `tandem view` child process that joins the run's
// domain (vendor, domain, mode and --secure of the run) and serves it on 127.0.0.1:PORT. It is
// no roster member, so the run never waits for it (ws_server.hpp: a client only loses its own
// oldest data); it is stopped (SIGTERM) when the run ends, and dies with its parent.
#pragma once
#include <sys/types.h>

#include <string>

#include "run_options.hpp"

namespace tandem::app {

class ViewChild {
 public:
  /// Starts the child; throws std::runtime_error when the run has no DDS vendor (--dds local).
  ViewChild(const RunArgs& a, const std::string& port);
  ~ViewChild();
  ViewChild(const ViewChild&) = delete;
  ViewChild& operator=(const ViewChild&) = delete;

 private:
  pid_t pid_ = -1;
};

}  // namespace tandem::app
