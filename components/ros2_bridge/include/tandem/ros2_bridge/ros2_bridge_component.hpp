// The ROS 2 bridge component (kind "ros2_bridge"): shows the run to a ROS 2 graph on the same
// DDS domain, and takes obstacle tracks from it (tandem/ros2_bridge/bridge.hpp says how).
//
// Consumes: the chosen tandem topics (settings.topics; default: the state, force, reference,
// telemetry, command, tracks and wind topics) as wire payloads, through taps on its readers;
// async runs with the obstacle input: tandem_msgs ObstacleTrackSet on
// rt/tandem/external/obstacle_tracks. Produces: the ROS 2 topics rt/tandem/... (outside the run's
// ports), and in async runs each ObstacleTrackSet from ROS 2 on tandem/obstacle_tracks as it came
// (as any outside source writes it; the controller judges the tracks as such).
//
// Lock-step: a roster member like the recorder: it steps with the every-step vehicle states (so
// the window holds no writer more than window_steps ahead of what it has forwarded), and takes
// nothing from ROS 2 (a live sample has no step; the digests would depend on when it arrived).
// Its digest covers the steps of those frames. Async: no gate; every tapped topic has a reader
// 1,000 samples deep per instance, as the recorder's.
#pragma once
#include <memory>

#include "tandem/ros2_bridge/bridge.hpp"
#include "tandem/runtime/component.hpp"

namespace tandem::ros2_bridge {

class Ros2BridgeComponent final : public runtime::Component {
 public:
  explicit Ros2BridgeComponent(const runtime::ComponentContext& ctx);
  ~Ros2BridgeComponent() override;
  void declare_ports(runtime::PortSet& ports) override;
  void initialize(runtime::StepIO& io) override;
  void step(runtime::StepIO& io) override;
  uint64_t digest() const override { return digest_; }
  /// What went to ROS 2 and what came from it.
  runtime::EndReport end_run(const runtime::RunEnd& end) override;
  const Bridge& bridge() const { return *bridge_; }

 private:
  std::string name_;
  BridgeConfig config_;
  bool has_vehicles_ = false;
  std::unique_ptr<Bridge> bridge_;
  std::vector<runtime::InputHandle<msg::VehicleState>> vehicles_;
  std::unique_ptr<transport::ErasedReader> inbound_;
  std::unique_ptr<transport::ErasedWriter> inbound_out_;
  uint64_t inbound_sets_ = 0;
  uint64_t digest_ = 0;
};

void register_ros2_bridge_component(runtime::ComponentRegistry& reg);

}  // namespace tandem::ros2_bridge
