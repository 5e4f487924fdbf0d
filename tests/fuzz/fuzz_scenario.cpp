// libFuzzer target: the scenario loader (load_scenario, as `tandem run` calls it). The input is
// a scenario file placed in scenarios/ of a mirror of the source tree, so its relative "file"
// blocks resolve as the real scenarios' do. Oracle: a rejection is a ConfigError naming the file;
// an accepted scenario's effective configuration parses again to the same configuration hash.
#include <string>

#include "fuzz_support.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/scenario/scenario.hpp"

using namespace tandem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const fuzz::Scratch scratch("scenario", "scenarios");
  static const std::string path = (scratch.root() / "scenarios" / "fuzz.json").string();
  fuzz::write_file(path, data, size);
  scenario::Scenario s;
  try {
    s = scenario::load_scenario(path);
  } catch (const config::ConfigError& e) {
    fuzz::expect_names(e, "fuzz.json");
    return 0;
  }
  // What a run hands its components: the effective configuration, parsed again.
  scenario::Scenario again;
  try {
    again = scenario::parse_scenario(s.effective, s.file);
  } catch (const config::ConfigError& e) {
    fuzz::fuzz_fail(std::string("the effective configuration of an accepted scenario is rejected: ") + e.what());
  }
  if (again.config_hash != s.config_hash) fuzz::fuzz_fail("the effective configuration does not parse to itself");
  for (const auto& src : s.obstacles)
    for (const auto& b : src.buildings) (void)scenario::building_wall_points(b);
  (void)s.rho_at(0.0);
  (void)s.rho_at(s.duration_s);
  return 0;
}
