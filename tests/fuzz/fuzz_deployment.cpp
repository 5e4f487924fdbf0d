// libFuzzer target: the deployment loader (load_deployment, as `tandem run --deploy` and
// `tandem launch` call it), with the queries the host makes of a loaded deployment. Oracle: a
// rejection is a ConfigError naming the file; every component of an accepted deployment is in
// exactly one process.
#include <string>

#include "deployment.hpp"
#include "fuzz_support.hpp"
#include "tandem/common/json_reader.hpp"

using namespace tandem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const fuzz::Scratch scratch("deployment", "deploy");
  static const std::string path = (scratch.root() / "deploy" / "fuzz.json").string();
  fuzz::write_file(path, data, size);
  app::Deployment d;
  try {
    d = app::load_deployment(path);
  } catch (const config::ConfigError& e) {
    fuzz::expect_names(e, "fuzz.json");
    return 0;
  }
  try {
    for (const auto& c : d.components) (void)d.process_of(c.name);
    if (!d.components.empty()) (void)d.run_owner();
    for (const auto& h : d.hosts) (void)d.processes_on(h.name);
    (void)app::async_hook_coupling_warning(d);
  } catch (const config::ConfigError& e) {
    fuzz::fuzz_fail(std::string("an accepted deployment fails a query: ") + e.what());
  }
  return 0;
}
