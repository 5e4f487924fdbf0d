// libFuzzer target: outside-track validation and fusion (controller::TrackFusion), as the
// controller and the monitor feed it from the obstacle-track topics. The input drives the
// source rules, then a sequence of sets, single updates and queries with arbitrary field values
// (NaN, infinities, extreme stamps) and clocks. Oracles (track_fusion.hpp): a rejected sample
// changes nothing (the fused picture is exactly the one without it); every obstacle handed to
// the controller is finite; every rejection is counted once.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "fuzz_support.hpp"
#include "tandem/controller/track_fusion.hpp"

using namespace tandem;
using controller::TrackFusion;
using controller::TrackObservation;

namespace {

double any_double(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0: return std::nan("");
    case 1: return INFINITY;
    case 2: return -INFINITY;
    case 3: return in.ConsumeFloatingPoint<double>();  // anything finite, up to DBL_MAX
    default: return in.ConsumeFloatingPointInRange<double>(-500.0, 500.0);
  }
}

int64_t any_time(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: return in.ConsumeIntegral<int64_t>();
    default: return in.ConsumeIntegralInRange<int64_t>(-5'000'000'000, 60'000'000'000);
  }
}

TrackObservation any_track(FuzzedDataProvider& in) {
  TrackObservation t;
  t.source_id = in.ConsumeIntegralInRange<uint32_t>(0, 4);
  t.track_id = in.ConsumeIntegralInRange<uint32_t>(0, 6);
  for (int i = 0; i < 3; ++i) t.p_world_m[i] = any_double(in);
  for (int i = 0; i < 3; ++i) t.v_world_m_s[i] = any_double(in);
  for (int i = 0; i < 3; ++i) t.extent_m[i] = any_double(in);
  t.stamp_ns = any_time(in);
  t.valid_from_ns = in.ConsumeBool() ? t.stamp_ns : any_time(in);
  t.valid_until_ns = in.ConsumeBool() && t.stamp_ns < INT64_MAX - 1'000'000'000 ? t.stamp_ns + 1'000'000'000 : any_time(in);
  t.varsigma = in.ConsumeBool() ? 0.0 : any_double(in);
  return t;
}

struct Picture {
  std::vector<controller::ObstacleInput> obstacles;
  std::vector<std::pair<uint32_t, uint32_t>> keys;
};

bool same(const Picture& a, const Picture& b) {
  if (a.keys != b.keys || a.obstacles.size() != b.obstacles.size()) return false;
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const auto& x = a.obstacles[i];
    const auto& y = b.obstacles[i];
    if (std::memcmp(x.p_world_m.data(), y.p_world_m.data(), 3 * sizeof(double)) != 0 ||
        std::memcmp(x.v_world_m_s.data(), y.v_world_m_s.data(), 3 * sizeof(double)) != 0 ||
        std::memcmp(&x.varsigma, &y.varsigma, sizeof(double)) != 0)
      return false;
  }
  return true;
}

Picture picture(TrackFusion f, int64_t run_ns, int64_t wall_ns) {  // a copy: querying expires tracks
  Picture p;
  f.obstacles_at(run_ns, wall_ns, p.obstacles, &p.keys);
  return p;
}

uint64_t total(const controller::TrackRejectCounts& c) {
  uint64_t n = 0;
  for (auto v : c) n += v;
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  std::vector<controller::TrackSourceRule> rules;
  const int n_rules = in.ConsumeIntegralInRange<int>(0, 4);
  for (int i = 0; i < n_rules; ++i) {
    controller::TrackSourceRule r;
    r.source_id = in.ConsumeIntegralInRange<uint32_t>(0, 4);
    r.wall_clock = in.ConsumeBool();
    if (in.ConsumeBool()) r.max_age_ns = in.ConsumeIntegralInRange<int64_t>(0, 10'000'000'000);
    if (in.ConsumeBool()) {
      Eigen::Vector3d lo, hi;
      for (int k = 0; k < 3; ++k) lo[k] = in.ConsumeFloatingPointInRange<double>(-1000, 0);
      for (int k = 0; k < 3; ++k) hi[k] = in.ConsumeFloatingPointInRange<double>(0, 1000);
      r.bounds = std::make_pair(lo, hi);
    }
    rules.push_back(r);
  }
  TrackFusion f(rules, in.ConsumeIntegralInRange<int64_t>(0, 1'000'000'000));
  int64_t run_ns = 0, wall_ns = 1'700'000'000'000'000'000;
  while (in.remaining_bytes() > 0) {
    run_ns += in.ConsumeIntegralInRange<int64_t>(0, 2'000'000'000);
    wall_ns += in.ConsumeIntegralInRange<int64_t>(-200'000'000, 2'000'000'000);
    const int op = in.ConsumeIntegralInRange<int>(0, 2);
    const Picture before = picture(f, run_ns, wall_ns);
    const uint64_t rejected_before = total(f.rejected());
    if (op == 0) {
      const TrackObservation t = any_track(in);
      TrackFusion g = f;
      g.accept_single(t, run_ns, wall_ns);
      const bool counted = total(g.rejected()) == rejected_before + 1;
      if (counted && !same(before, picture(g, run_ns, wall_ns)))
        fuzz::fuzz_fail("a rejected single update changed the fused picture");
      if (!counted && total(g.rejected()) != rejected_before) fuzz::fuzz_fail("a single update counted twice");
      f = g;
    } else if (op == 1) {
      const uint32_t carrier = in.ConsumeIntegralInRange<uint32_t>(0, 4);
      std::vector<TrackObservation> set;
      const int n = in.ConsumeIntegralInRange<int>(0, 5);
      for (int i = 0; i < n; ++i) set.push_back(any_track(in));
      f.accept_set(carrier, set, run_ns, wall_ns);
      if (total(f.rejected()) > rejected_before + set.size()) fuzz::fuzz_fail("a set counted more rejections than tracks");
    } else {
      Picture now;
      f.obstacles_at(run_ns, wall_ns, now.obstacles, &now.keys);
      for (const auto& o : now.obstacles)
        if (!o.p_world_m.allFinite() || !o.v_world_m_s.allFinite() || !std::isfinite(o.varsigma))
          fuzz::fuzz_fail("a non-finite obstacle reaches the controller");
    }
  }
  return 0;
}
