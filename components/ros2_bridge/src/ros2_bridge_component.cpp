#include "tandem/ros2_bridge/ros2_bridge_component.hpp"

#include "tandem/common/digest.hpp"
#include "tandem/transport/qos_loader.hpp"

namespace tandem::ros2_bridge {

namespace {
constexpr uint32_t kVehicles = 2;
constexpr int32_t kTapDepth = 1000;  // [samples per instance] as the recorder's readers
}  // namespace

Ros2BridgeComponent::Ros2BridgeComponent(const runtime::ComponentContext& ctx)
    : name_(ctx.name), config_(parse_settings(ctx.settings, "ros2_bridge " + ctx.name, ctx.mode)) {
  has_vehicles_ = runtime::roster_writes(ctx.roster, "tandem/vehicle_state");
}

Ros2BridgeComponent::~Ros2BridgeComponent() = default;

void Ros2BridgeComponent::declare_ports(runtime::PortSet& ports) {
  const bool gated = config_.mode == transport::RunMode::Lockstep;
  for (uint32_t id = 1; gated && has_vehicles_ && id <= kVehicles; ++id)
    vehicles_.push_back(ports.input<msg::VehicleState>("tandem/vehicle_state", {.key = id}));
  bridge_ = std::make_unique<Bridge>(
      config_, transport::default_topic_table(), transport::default_qos_profiles(),
      [&ports](const transport::TopicSpec& spec, const transport::TypeOps& ops, const transport::QosProfile& q) {
        return ports.outside_writer(spec, ops, q);
      });
  const auto& routes = bridge_->routes();
  for (std::size_t i = 0; i < routes.size(); ++i) {
    const bool shares_gate = gated && has_vehicles_ && routes[i].info->name == "tandem/vehicle_state";
    ports.tap(
        routes[i].info->name, routes[i].ops, [this, i](const transport::RawSample& raw) { bridge_->on_sample(i, raw); },
        shares_gate ? 0 : kTapDepth);
  }
  if (!gated && config_.obstacle_input) {
    // Written as an outside source writes (tandem inject, any DDS application): the sets keep the
    // header ROS 2 gave them, and the executor neither stamps nor counts them as the bridge's.
    const transport::TopicInfo& t = transport::default_topic_table().at(Bridge::inbound_tandem_topic());
    inbound_ = ports.outside_reader(Bridge::inbound_spec(), transport::TypeOps::of<msg::ObstacleTrackSet>(),
                                    ros2_default_qos());
    inbound_out_ = ports.outside_writer(t.spec(), transport::TypeOps::of<msg::ObstacleTrackSet>(),
                                        transport::default_topic_table().qos(t.name, config_.mode, transport::default_qos_profiles()));
  }
}

void Ros2BridgeComponent::initialize(runtime::StepIO&) { digest_ = common::Digest().u64(0).value(); }

void Ros2BridgeComponent::step(runtime::StepIO& io) {
  common::Digest d;
  d.u64(digest_).u64(io.k());
  for (const auto& h : vehicles_) {
    const msg::VehicleState* m = io.get(h);
    d.u64(m ? m->header.step : ~0ull);
  }
  digest_ = d.value();
  if (inbound_) {
    inbound_->take(
        [&](const void* p) {
          inbound_out_->write(p);
          ++inbound_sets_;
        },
        SIZE_MAX);
  }
}

runtime::EndReport Ros2BridgeComponent::end_run(const runtime::RunEnd&) {
  runtime::EndReport r;
  const Bridge::Counts& c = bridge_->counts();
  r.log.push_back("ros2_bridge " + name_ + ": " + std::to_string(c.forwarded) + " samples to " +
                  std::to_string(c.per_ros2_topic.size()) + " ROS 2 topics" +
                  (c.undecodable ? ", " + std::to_string(c.undecodable) + " undecodable payloads not sent" : "") +
                  (inbound_ ? "; " + std::to_string(inbound_sets_) + " obstacle track sets from ROS 2" : ""));
  return r;
}

void register_ros2_bridge_component(runtime::ComponentRegistry& reg) {
  reg.add("ros2_bridge", [](const runtime::ComponentContext& ctx) { return std::make_unique<Ros2BridgeComponent>(ctx); });
}

}  // namespace tandem::ros2_bridge
