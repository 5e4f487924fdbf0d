// wind component: the scenario's wind field (time windows of uniform wind, shelter boxes).
//
// Consumes: nothing.
// Produces: tandem/wind_field once, at step 0 (transient-local: late joiners still get it).
#include "tandem/common/digest.hpp"
#include "tandem/runtime/msg_eigen.hpp"
#include "tandem/scenario/shell_params.hpp"
#include "tandem/shells/shells.hpp"

namespace tandem::shells {

namespace {

class WindComponent final : public runtime::Component {
 public:
  explicit WindComponent(scenario::WindShellParams p) : field_(std::move(p.field)) {}

  void declare_ports(runtime::PortSet& ports) override {
    out_ = ports.output<msg::WindField>("tandem/wind_field", runtime::Schedule::once_at(0));
  }

  void initialize(runtime::StepIO& io) override {
    msg::WindField m;
    for (const auto& w : field_.windows) m.windows.push_back({w.t_start_ns, w.t_end_ns, runtime::to_array(w.v_world_m_s)});
    for (const auto& b : field_.shelters)
      m.shelters.push_back({runtime::to_array(b.min_world_m), runtime::to_array(b.max_world_m), b.factor});
    io.publish(out_, m);
    common::Digest d;
    for (const auto& w : m.windows) d.u64(static_cast<uint64_t>(w.t_start_ns)).u64(static_cast<uint64_t>(w.t_end_ns)).bytes(w.v_world_m_s.data(), 24);
    for (const auto& b : m.shelters) d.bytes(b.min_world_m.data(), 24).bytes(b.max_world_m.data(), 24).f64(b.factor);
    digest_ = d.value();
  }

  void step(runtime::StepIO&) override {}
  uint64_t digest() const override { return digest_; }

 private:
  physics::WindField field_;
  runtime::OutputHandle<msg::WindField> out_;
  uint64_t digest_ = 0;
};

}  // namespace

/// The inverse, for consumers of tandem/wind_field.
physics::WindField wind_from_msg(const msg::WindField& m) {
  physics::WindField f;
  for (const auto& w : m.windows) f.windows.push_back({w.t_start_ns, w.t_end_ns, runtime::to_eigen(w.v_world_m_s)});
  for (const auto& b : m.shelters)
    f.shelters.push_back({runtime::to_eigen(b.min_world_m), runtime::to_eigen(b.max_world_m), b.factor});
  return f;
}

void register_wind_component(runtime::ComponentRegistry& reg) {
  reg.add("wind", [](const runtime::ComponentContext& ctx) {
    return std::make_unique<WindComponent>(scenario::wind_shell_params(ctx.scenario));
  });
}

}  // namespace tandem::shells
