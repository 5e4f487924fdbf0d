// The readers of a scenario's top-level blocks, shared by parse_scenario (which validates a whole
// scenario) and the shells' parameter readers (shell_params.cpp), so that each block has one
// format and one set of checks. Each reader is strict (unknown key, missing key, wrong type, bad
// value: an error naming the file and the JSON path), fills its fields of `s` and writes the
// block's effective form into `eff`. Readers whose block depends on another block say which
// fields of `s` they need filled first.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "tandem/cable/cable_params.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/controller/controller_params.hpp"
#include "tandem/helicopter/adaptation.hpp"
#include "tandem/helicopter/params.hpp"
#include "tandem/scenario/scenario.hpp"

namespace tandem::scenario::detail {

/// name, description, duration_s (and steps), seed: keys of the root object.
void read_header(config::JsonReader& root, Scenario& s, nlohmann::json& eff);
void read_environment(config::JsonReader e, Scenario& s, nlohmann::json& eff);
void read_vehicles(config::JsonReader vs, Scenario& s, nlohmann::json& eff);
void read_payload(config::JsonReader p, Scenario& s, nlohmann::json& eff);
struct HelicopterBlock {
  helicopter::Params params;
  helicopter::AdaptationGains adaptation_gains;
};
/// The helicopter's params and adaptation gains (the cores' loaders), written inline; `source`
/// names the scenario file (a block may be {"file": ...} relative to it).
HelicopterBlock read_helicopter(config::JsonReader h, const std::string& source, nlohmann::json& eff);
/// The cable's parameters as the cable model uses them, gravity and air density from
/// $.environment and the payload mass from $.payload (needs read_environment, read_payload).
cable::CableParams read_cable(config::JsonReader c, const std::string& source, Scenario& s, nlohmann::json& eff);
controller::ControllerParams read_controller(config::JsonReader c, const std::string& source, nlohmann::json& eff);
void read_reference(config::JsonReader ref, Scenario& s, nlohmann::json& eff);
void read_rho_schedule(config::JsonReader rs, Scenario& s, nlohmann::json& eff);
/// Needs s.steps (read_header): the constant wind blows until past the last step.
void read_wind(config::JsonReader w, Scenario& s, nlohmann::json& eff);
void read_obstacles(config::JsonReader os, Scenario& s, nlohmann::json& eff);
/// Needs s.obstacles (read_obstacles): a source id names one source, scripted or external.
void read_external_sources(config::JsonReader xs, Scenario& s, nlohmann::json& eff);
void read_lockstep(config::JsonReader l, Scenario& s, nlohmann::json& eff);
void read_monitor(config::JsonReader m, Scenario& s, nlohmann::json& eff);

}  // namespace tandem::scenario::detail
