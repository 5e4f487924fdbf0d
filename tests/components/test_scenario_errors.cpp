// One test per kind of scenario mistake: each error names the file and the JSON path.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tandem/scenario/scenario.hpp"
#include "tandem/scenario/shell_params.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/helicopter/params.hpp"

namespace {

const std::string kSrc = std::getenv("TANDEM_SOURCE_DIR") ? std::getenv("TANDEM_SOURCE_DIR") : ".";
const std::string kFigureEight = kSrc + "/scenarios/figure-eight.json";

nlohmann::json figure_eight() { return tandem::config::read_json_file(kFigureEight); }

/// Writes `j` next to the real scenario (so its relative {"file": ...} references resolve)
/// and returns the error message of loading it.
std::string load_error(const nlohmann::json& j, const std::vector<std::string>& overrides = {}) {
  const std::string path = kSrc + "/scenarios/.test-" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << j.dump(2);
  std::string msg;
  try {
    tandem::scenario::load_scenario(path, overrides);
  } catch (const std::exception& e) {
    msg = e.what();
  }
  std::filesystem::remove(path);
  EXPECT_FALSE(msg.empty()) << "loading succeeded";
  EXPECT_NE(msg.find(".test-"), std::string::npos) << "error does not name the file: " << msg;
  return msg;
}

}  // namespace

TEST(Scenario, ShippedScenariosLoad) {
  for (const char* f : {"figure-eight.json", "city.json"}) {
    const auto s = tandem::scenario::load_scenario(kSrc + "/scenarios/" + f);
    EXPECT_GT(s.steps, 0u);
    // The effective configuration loads again to the same thing (components re-read it).
    const auto again = tandem::scenario::parse_scenario(s.effective, "effective");
    EXPECT_EQ(again.config_hash, s.config_hash) << f;
  }
  const auto fe = tandem::scenario::load_scenario(kFigureEight);
  EXPECT_EQ(fe.steps, 240000u);
  EXPECT_DOUBLE_EQ(fe.rho_at(189.999), 0.5);
  EXPECT_DOUBLE_EQ(fe.rho_at(190.0), 2.0 / 3.0);
}

TEST(Scenario, UnknownKeyIsNamed) {
  auto j = figure_eight();
  j["wind"]["windows"][0]["t_stop_s"] = 1.0;
  const auto m = load_error(j);
  EXPECT_NE(m.find("$.wind.windows[0].t_stop_s: unknown key"), std::string::npos) << m;
}

TEST(Scenario, UnknownTopLevelKeyIsNamed) {
  auto j = figure_eight();
  j["durration_s"] = 3;
  EXPECT_NE(load_error(j).find("$.durration_s: unknown key"), std::string::npos);
}

TEST(Scenario, MissingKeyIsNamed) {
  auto j = figure_eight();
  j["payload"].erase("initial_position_m");
  EXPECT_NE(load_error(j).find("$.payload.initial_position_m: missing"), std::string::npos);
}

TEST(Scenario, WrongTypeIsNamed) {
  auto j = figure_eight();
  j["vehicles"][1]["initial_position_m"] = "5,2,0.25";
  const auto m = load_error(j);
  EXPECT_NE(m.find("$.vehicles[1].initial_position_m: expected an array of 3 numbers"), std::string::npos) << m;
}

TEST(Scenario, BadValueIsNamed) {
  auto j = figure_eight();
  j["rho_schedule"][1]["rho"] = 1.5;
  EXPECT_NE(load_error(j).find("$.rho_schedule[1].rho: must be inside (0, 1)"), std::string::npos);
  auto k = figure_eight();
  k["duration_s"] = -1;
  EXPECT_NE(load_error(k).find("$.duration_s: value -1"), std::string::npos);
}

TEST(Scenario, InconsistentValuesAreNamed) {
  auto j = figure_eight();
  j["wind"]["windows"][0]["t_end_s"] = 10.0;  // before t_start_s = 37.5
  EXPECT_NE(load_error(j).find("$.wind.windows[0].t_end_s: must be after t_start_s"), std::string::npos);
}

TEST(Scenario, CoreSectionErrorsNameTheSection) {
  auto j = figure_eight();
  j["controller"]["task2_distance"]["d_min_m"] = "three";
  const auto m = load_error(j);
  EXPECT_NE(m.find("$.controller"), std::string::npos) << m;
  EXPECT_NE(m.find("d_min_m"), std::string::npos) << m;
}

TEST(Scenario, CableEnvironmentConflictIsNamed) {
  auto j = figure_eight();
  j["environment"]["gravity_m_s2"] = 9.81;  // table1.json says 9.7917
  const auto m = load_error(j);
  EXPECT_NE(m.find("$.cable.gravity_m_s2: differs from $.environment"), std::string::npos) << m;
}

TEST(Scenario, BadOverrideIsNamed) {
  EXPECT_NE(load_error(figure_eight(), {"lockstep.windw_steps=3"}).find("has no key 'windw_steps'"), std::string::npos);
  EXPECT_NE(load_error(figure_eight(), {"lockstep.window_steps=0"}).find("$.lockstep.window_steps: value 0"),
            std::string::npos);
  EXPECT_NE(load_error(figure_eight(), {"lockstep.progress_every_steps=65"}).find("$.lockstep.progress_every_steps: value 65"),
            std::string::npos);
}

TEST(Scenario, InvalidJsonAndMissingFileAreNamed) {
  const std::string path = kSrc + "/scenarios/.test-bad-" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << "{ \"name\": \"x\", }";
  try {
    tandem::scenario::load_scenario(path);
    FAIL() << "invalid JSON loaded";
  } catch (const tandem::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": invalid JSON at byte"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(tandem::scenario::load_scenario(path), tandem::config::ConfigError);
}

// Found by tests/fuzz (regressions/scenario, regressions/campaign).
TEST(Scenario, MissingBlockFileNamesTheScenarioAndTheBlock) {
  auto j = figure_eight();
  j["cable"] = {{"file", "../components/cable/core/params/no-such-table.json"}};
  const auto m = load_error(j);
  EXPECT_NE(m.find("$.cable.file: "), std::string::npos) << m;
  EXPECT_NE(m.find("no-such-table.json: cannot open file"), std::string::npos) << m;
}

TEST(Scenario, NumberBeyondDoubleRangeIsNamed) {
  const std::string path = kSrc + "/scenarios/.test-range-" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << "{ \"name\": 1e400 }";
  try {
    tandem::scenario::load_scenario(path);
    FAIL() << "1e400 loaded";
  } catch (const tandem::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": invalid JSON"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// The wind-tolerance campaign's keys: a constant wind over the whole run, and the payload mass.
TEST(Scenario, ConstantWindAndPayloadMass) {
  auto j = figure_eight();
  j["wind"]["constant_v_world_m_s"] = {10.0, 0.0, 0.0};
  j["payload"]["mass_kg"] = 3.0;
  // Beside the shipped scenarios (its parameter files are found relative to it), removed also
  // when the load throws.
  const std::string path = kSrc + "/scenarios/.test-ok-" + std::to_string(::getpid()) + ".json";
  struct RemoveAtExit {
    std::string path;
    ~RemoveAtExit() { std::filesystem::remove(path); }
  } remove_at_exit{path};
  std::ofstream(path) << j.dump(2);
  const auto s = tandem::scenario::load_scenario(path);
  // The scenario's own window (5.5 m/s from 37.5 s to 120 s) adds to the constant wind.
  EXPECT_DOUBLE_EQ(s.wind.at(Eigen::Vector3d::Zero(), 0).x(), 10.0);
  EXPECT_DOUBLE_EQ(s.wind.at(Eigen::Vector3d::Zero(), 50'000'000'000).x(), 15.5);
  EXPECT_DOUBLE_EQ(s.wind.at(Eigen::Vector3d::Zero(), 240'000'000'000).x(), 10.0);  // the last step too
  EXPECT_DOUBLE_EQ(s.effective["cable"]["payload_mass_kg"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(*s.payload_mass_kg, 3.0);
  const auto again = tandem::scenario::parse_scenario(s.effective, "effective");
  EXPECT_EQ(again.config_hash, s.config_hash);
  EXPECT_EQ(again.wind.windows.size(), s.wind.windows.size());
  // Without the keys: no wind at t = 0, Table 1's 1.5 kg.
  const auto fe = tandem::scenario::load_scenario(kFigureEight);
  EXPECT_DOUBLE_EQ(fe.wind.at(Eigen::Vector3d::Zero(), 0).norm(), 0.0);
  EXPECT_DOUBLE_EQ(*fe.payload_mass_kg, 1.5);
}

TEST(Scenario, BadConstantWindIsNamed) {
  auto j = figure_eight();
  j["wind"]["constant_v_world_m_s"] = {10.0, 0.0};
  auto m = load_error(j);
  EXPECT_NE(m.find("$.wind.constant_v_world_m_s: expected an array of 3 numbers"), std::string::npos) << m;
  j["wind"]["constant_v_world_m_s"] = {1000.0, 0.0, 0.0};
  m = load_error(j);
  EXPECT_NE(m.find("$.wind.constant_v_world_m_s: expected a finite wind of at most 100 m/s"), std::string::npos) << m;
}

TEST(Scenario, BadPayloadMassIsNamed) {
  auto j = figure_eight();
  j["payload"]["mass_kg"] = -1.0;
  auto m = load_error(j);
  EXPECT_NE(m.find("$.payload.mass_kg:"), std::string::npos) << m;
  j["payload"]["mass_kg"] = "heavy";
  m = load_error(j);
  EXPECT_NE(m.find("$.payload.mass_kg: expected a number"), std::string::npos) << m;
}

// Each shell reads its own blocks of the effective configuration (shell_params.hpp): the same
// values as the whole parse, and a clear error when a block it needs lacks a key.
TEST(ShellParams, SameValuesAsTheWholeParse) {
  namespace sc = tandem::scenario;
  for (const char* f : {"figure-eight.json", "city.json", "figure-eight-external.json"}) {
    SCOPED_TRACE(f);
    const sc::Scenario s = sc::load_scenario(kSrc + "/scenarios/" + f, {"lockstep.coupling=gauss_seidel"});
    const nlohmann::json& e = s.effective;
    const auto heli = tandem::helicopter::params_from_json(e.at("helicopter").at("params"), "test");
    const sc::VehicleGeometry g = sc::vehicle_geometry(e);
    EXPECT_EQ(g.l_joint_m, heli.l_joint_m);
    EXPECT_EQ(g.R_mr_m, heli.R_mr_m);

    const sc::CableShellParams cable = sc::cable_shell_params(e);
    EXPECT_EQ(cable.coupling, "gauss_seidel");
    EXPECT_EQ(cable.cable_initial, s.cable_initial);
    EXPECT_EQ(cable.cable.payload_mass_kg, *s.payload_mass_kg);
    EXPECT_EQ(cable.cable.gravity_m_s2, s.gravity_m_s2);
    EXPECT_EQ(cable.vehicles[1].p_world_m, s.vehicles[1].p_world_m);
    EXPECT_EQ(cable.l_joint_m, heli.l_joint_m);

    const sc::HelicopterShellParams h = sc::helicopter_shell_params(e);
    EXPECT_EQ(h.vehicle.m_kg, heli.m_kg);
    EXPECT_EQ(h.air_density_kg_m3, s.air_density_kg_m3);
    EXPECT_EQ(h.command_latency_steps, s.command_latency_steps);

    const sc::ControllerShellParams c = sc::controller_shell_params(e);
    EXPECT_EQ(c.obstacles.size(), s.obstacles.size());
    EXPECT_EQ(c.external_sources.size(), s.external_sources.size());
    EXPECT_EQ(c.controller.to_json(), e.at("controller"));

    const sc::MonitorShellParams m = sc::monitor_shell_params(e);
    EXPECT_EQ(m.name, s.name);
    EXPECT_EQ(m.csv_rate_hz, s.csv_rate_hz);
    EXPECT_EQ(m.wind.windows.size(), s.wind.windows.size());
    EXPECT_EQ(m.geometry.R_mr_m, heli.R_mr_m);

    const sc::MissionShellParams mi = sc::mission_shell_params(e);
    EXPECT_EQ(sc::rho_at(mi.rho_schedule, 190.0), s.rho_at(190.0));
    EXPECT_EQ(mi.reference.kind, s.reference.kind);
    EXPECT_EQ(sc::wind_shell_params(e).field.windows.size(), s.wind.windows.size());
    EXPECT_EQ(sc::obstacle_sources_params(e).scenario_name, s.name);
  }
}

TEST(ShellParams, MissingKeyIsNamed) {
  nlohmann::json e = tandem::scenario::load_scenario(kFigureEight).effective;
  e.at("lockstep").erase("coupling");
  try {
    tandem::scenario::cable_shell_params(e);
    FAIL() << "no error";
  } catch (const tandem::config::ConfigError& err) {
    const std::string msg = err.what();
    EXPECT_NE(msg.find("effective configuration"), std::string::npos) << msg;
    EXPECT_NE(msg.find("$.lockstep.coupling"), std::string::npos) << msg;
  }
  e = tandem::scenario::load_scenario(kFigureEight).effective;
  e.erase("helicopter");
  EXPECT_THROW(tandem::scenario::vehicle_geometry(e), tandem::config::ConfigError);
}
