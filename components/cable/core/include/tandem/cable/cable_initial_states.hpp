// Initial states of the cable and payload, computed by the core (cable-payload-model.md).
//
// (a) resting_on_ground(): the payload resting on the ground and each cable lying slack on
//     the ground between its joint and the payload, as the paper's scenario starts (vehicles
//     on the ground at z = 0.25 m, payload at [6, 2, 0]). Every link is laid at exactly its
//     rest length and every mass at its ground equilibrium depth m g / k_g, so the state is
//     at rest up to rounding; a static Newton solve then polishes it (this only matters
//     when a joint is higher than one link above the ground and part of the cable hangs).
// (b) hanging_equilibrium(): the static equilibrium under two given joint positions,
//     solved by a damped (Levenberg-Marquardt) Newton iteration on the net static force of
//     every mass (springs, gravity, ground, and optionally the drag of a steady wind on the
//     masses at rest), with an energy line search.
//
// Both return states with zero velocities and throw std::runtime_error (with the reached
// residual) if the solve does not converge, std::invalid_argument for impossible inputs.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <tandem/cable/cable_model.hpp>

namespace tandem::cable {

struct EquilibriumOptions {
  int max_iterations = 1000;
  /// Converged when the largest net static force on any free mass is below this.
  double force_tolerance_n = 1e-9;
  /// Steady wind acting on the masses at rest (air friction + drag of v_rel = -w(p, t_ns)).
  /// Null: no wind. The field is evaluated at the current iterate's positions.
  const WindField* wind = nullptr;
  int64_t wind_t_ns = 0;
  /// Hold the payload at this position (a constrained equilibrium, e.g. for a disturbance).
  std::optional<Eigen::Vector3d> pinned_payload_world_m;
};

struct EquilibriumReport {
  int iterations = 0;
  double max_residual_n = 0.0;  // largest net force on a free mass at the returned state
};

/// Static equilibrium of the chains hanging from the joints at joints_world_m (W).
CableState hanging_equilibrium(const CableModel& model, const std::array<Eigen::Vector3d, kCableCount>& joints_world_m,
                               const EquilibriumOptions& opt = {}, EquilibriumReport* report = nullptr);

/// Newton-polishes a given state to static equilibrium (velocities set to zero).
CableState solve_static(const CableModel& model, CableState guess,
                        const std::array<Eigen::Vector3d, kCableCount>& joints_world_m,
                        const EquilibriumOptions& opt = {}, EquilibriumReport* report = nullptr);

/// Payload resting on the ground at payload_xy_world_m, cables lying slack between the joints
/// and the payload. Cable 0 is laid to the left of the line joint -> payload, cable 1 to the
/// left of its own line (so for joints on opposite sides of the payload they lie on
/// opposite sides). Throws std::invalid_argument if a cable is too short to lie slack.
CableState resting_on_ground(const CableModel& model, const std::array<Eigen::Vector3d, kCableCount>& joints_world_m,
                             const Eigen::Vector2d& payload_xy_world_m, EquilibriumReport* report = nullptr);

/// Net static force on every mass (3 per mass, CableState order) at zero velocity: springs
/// (hook springs to the joints included), gravity, ground repulsion, and the optional
/// steady wind. What the equilibrium solve drives to zero; exposed for tests.
Eigen::VectorXd static_forces(const CableModel& model, const CableState& state,
                              const std::array<Eigen::Vector3d, kCableCount>& joints_world_m,
                              const WindField* wind = nullptr, int64_t wind_t_ns = 0);

}  // namespace tandem::cable
