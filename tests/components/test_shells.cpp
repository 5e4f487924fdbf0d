// Component tier: a shell on the in-process transport gives exactly the numbers of its core.
#include <gtest/gtest.h>

#include <cmath>

#include "tandem/app/builtin_components.hpp"
#include "tandem/shells/shells.hpp"
#include "tandem/scenario/scenario.hpp"
#include "tandem/cable/cable_initial_states.hpp"
#include "tandem/cable/cable_model.hpp"
#include "tandem/helicopter/params.hpp"
#include "tandem/runtime/lockstep_executor.hpp"
#include "tandem/runtime/msg_eigen.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/vendor.hpp"

namespace rt = tandem::runtime;
namespace tr = tandem::transport;
namespace msg = tandem::msg;

namespace {

const std::string kSrc = std::getenv("TANDEM_SOURCE_DIR") ? std::getenv("TANDEM_SOURCE_DIR") : ".";

/// The joint of vehicle i at t: a slow sway along x around its start, analytic velocity.
tandem::physics::PointState joint_at(const Eigen::Vector3d& p0, int i, double t) {
  const double w = 1.3 + 0.4 * i;
  return {p0 + Eigen::Vector3d(0.3 * std::sin(w * t), 0.0, 0.1 * std::sin(0.5 * w * t)),
          Eigen::Vector3d(0.3 * w * std::cos(w * t), 0.0, 0.05 * w * std::cos(0.5 * w * t))};
}

class JointDriver : public rt::Component {
 public:
  explicit JointDriver(std::array<Eigen::Vector3d, 2> p0) : p0_(p0) {}
  void declare_ports(rt::PortSet& p) override {
    // One output per vehicle: the topic is partitioned by key, as the helicopters write it.
    for (uint32_t id = 1; id <= 2; ++id)
      out_[id - 1] = p.output<msg::VehicleState>("tandem/vehicle_state", rt::Schedule::every_step(), id);
  }
  void initialize(rt::StepIO& io) override { publish(io, 0.0); }
  void step(rt::StepIO& io) override { publish(io, static_cast<double>(io.k() + 1) * 1e-3); }
  uint64_t digest() const override { return 0; }

 private:
  void publish(rt::StepIO& io, double t) {
    for (uint32_t id = 1; id <= 2; ++id) {
      const auto j = joint_at(p0_[id - 1], static_cast<int>(id), t);
      msg::VehicleState v;
      v.vehicle_id = id;
      v.p_joint_world_m = rt::to_array(j.p_world_m);
      v.v_joint_world_m_s = rt::to_array(j.v_world_m_s);
      io.publish(out_[id - 1], v);
    }
  }
  std::array<Eigen::Vector3d, 2> p0_;
  std::array<rt::OutputHandle<msg::VehicleState>, 2> out_;
};

class PayloadProbe : public rt::Component {
 public:
  void declare_ports(rt::PortSet& p) override { in_ = p.input<msg::PayloadState>("tandem/payload_state", {}); }
  void initialize(rt::StepIO&) override {}
  void step(rt::StepIO& io) override { last = *io.get(in_); }
  uint64_t digest() const override { return 0; }
  msg::PayloadState last;

 private:
  rt::InputHandle<msg::PayloadState> in_;
};

}  // namespace

TEST(CableShell, SameNumbersAsTheCore) {
  tandem::app::register_builtin_components();
  auto s = tandem::scenario::load_scenario(kSrc + "/scenarios/figure-eight.json",
                                      {"payload.cable_initial=hanging", "vehicles.0.initial_position_m=[2,0,6]",
                                       "vehicles.1.initial_position_m=[-2,0,6]", "wind.windows.0.t_start_s=0.2"});
  const double l_joint =
      tandem::helicopter::params_from_json(s.effective.at("helicopter").at("params"), "test").l_joint_m;
  const std::array<Eigen::Vector3d, 2> joints0 = {s.vehicles[0].p_world_m - Eigen::Vector3d(0, 0, l_joint),
                                                  s.vehicles[1].p_world_m - Eigen::Vector3d(0, 0, l_joint)};
  constexpr uint64_t kSteps = 1500;

  // The shell, with a scripted joint driver, the real wind component and a probe.
  auto participant = tr::make_participant({tr::Vendor::Local, 78});
  const std::vector<rt::RosterMember> roster = {{1, "driver", "test"}, {2, "cable", "cable"}, {3, "wind", "wind"}, {4, "probe", "test"}};
  rt::RunOptions o;
  o.steps = kSteps;
  o.run_id = 7;
  rt::LockstepExecutor exec(*participant,
                    [](const std::string& t) { return tr::default_topic_table().qos(t, tr::RunMode::Lockstep, tr::default_qos_profiles()); },
                    roster, o);
  exec.add(roster[0], std::make_unique<JointDriver>(joints0));
  for (int i : {1, 2}) {
    rt::ComponentContext ctx;
    ctx.name = roster[i].name;
    ctx.kind = roster[i].kind;
    ctx.component_id = roster[i].component_id;
    ctx.scenario = s.effective;
    ctx.roster = roster;
    exec.add(roster[i], rt::ComponentRegistry::instance().make(ctx));
  }
  auto probe = std::make_unique<PayloadProbe>();
  PayloadProbe* pr = probe.get();
  exec.add(roster[3], std::move(probe));
  const rt::RunResult r = exec.run();
  ASSERT_EQ(r.exit_code(), 0) << r.message;

  // The core alone, with the same joint states and wind.
  nlohmann::json block = s.effective.at("cable");
  block["gravity_m_s2"] = s.gravity_m_s2;
  block["air_density_kg_m3"] = s.air_density_kg_m3;
  tandem::cable::CableModel model(tandem::cable::load_cable_params(block, "test"));
  // The probe's last iteration is kSteps - 1, where it holds the payload frame of that step:
  // the core's state after kSteps - 1 steps.
  tandem::cable::CableState state = tandem::cable::hanging_equilibrium(model, joints0);
  const Eigen::Vector3d p_start = state.p_world_m(state.payload_index());
  for (uint64_t k = 0; k + 1 < kSteps; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    model.step(state, {joint_at(joints0[0], 1, t), joint_at(joints0[1], 2, t)}, s.wind, static_cast<int64_t>(k) * 1'000'000,
               1'000'000);
  }
  const Eigen::Vector3d p_core = state.p_world_m(state.payload_index());
  EXPECT_EQ(pr->last.header.step, kSteps - 1);
  EXPECT_EQ(pr->last.p_world_m[0], p_core.x());
  EXPECT_EQ(pr->last.p_world_m[1], p_core.y());
  EXPECT_EQ(pr->last.p_world_m[2], p_core.z());
  // The payload really moved (the comparison would be empty otherwise).
  EXPECT_GT((p_core - p_start).norm(), 1e-3);
}
