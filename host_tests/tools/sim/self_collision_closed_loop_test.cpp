// Self-collision in closed loop, on a free site (no obstacle within reach):
// the operator pulls the bucket in and down towards the body. With the
// bucket-house, bucket-tracks and stick-tracks pairs configured the machine
// stops at k from its own body: the self-clearance in telemetry never goes
// below k and does come within k + 5 cm of it, nothing latches, and the
// outcome is the sticky stop. Without the pairs the same run drives the
// bucket into the machine (the pairs' exact clearance, computed here in
// double from the posed spheres, goes below k).
#include <gtest/gtest.h>

#include <cmath>

#include "core/clearance/self_clearance.hpp"
#include "core/kinematics/excavator_kinematics.hpp"
#include "host_tests/tools/sim/closed_loop_dig.hpp"
#include "test_tables.hpp"
#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"

namespace {

tools::sim::RunResult RunPull(bool pairs) {
  return closed_loop::Run(closed_loop::FreeTables(), "self_collision_test.json", [&](tools::sim::Scenario& s) {
    if (!pairs) s.self_collision_pairs = 0;
  });
}

double ExactSelf(const core::TablesView& t, const core::JointAngles& q) {
  const core::ExcavatorPoses fk = core::ForwardKinematics(t.kinematics, q);
  const std::uint32_t pairs[3][2] = {{core::kLinkHouse, core::kLinkBucket},
                                     {core::kLinkTracks, core::kLinkBucket},
                                     {core::kLinkTracks, core::kLinkStick}};
  double best = 1e300;
  for (const auto& p : pairs) {
    const core::LinkModel& a = t.model.links[p[0]];
    const core::LinkModel& b = t.model.links[p[1]];
    for (std::uint32_t i = 0; i < a.sphere_count; ++i) {
      const core::Vec3Um ca = core::Apply(fk.link[p[0]], a.spheres[i].centre_um);
      for (std::uint32_t j = 0; j < b.sphere_count; ++j) {
        const core::Vec3Um cb = core::Apply(fk.link[p[1]], b.spheres[j].centre_um);
        const double d = std::hypot(static_cast<double>(ca.x) - cb.x, static_cast<double>(ca.y) - cb.y,
                                    static_cast<double>(ca.z) - cb.z);
        best = std::min(best, d - a.spheres[i].radius_um - b.spheres[j].radius_um);
      }
    }
  }
  return best;
}

TEST(SelfCollisionClosedLoop, PullingTheBucketInStopsAtK) {
  const tools::sim::RunResult on = RunPull(true);
  ASSERT_TRUE(on.tables_valid) << on.tables_error;
  ASSERT_FALSE(on.trace.samples.empty());
  const std::int32_t k = 100000;
  std::int32_t min_self = INT32_MAX;
  double min_exact = 1e300;
  std::size_t stuck_by_self = 0;
  for (const auto& s : on.trace.samples) {
    const core::TelemetryRecord& t = s.telemetry;
    ASSERT_EQ(t.fault, core::FaultCode::kNone) << t.cycle;
    ASSERT_NE(t.self_pair, core::kNoSelfPair) << "the self-clearance is in every record";
    min_self = std::min(min_self, t.self_clearance_um);
    min_exact = std::min(min_exact, ExactSelf(closed_loop::FreeTables().view, t.setpoint));
    stuck_by_self += t.outcome == core::FilterOutcome::kStuck && t.self_clearance_um < k + 20000;
  }
  std::printf("self-clearance: telemetry min %d um, exact min at the setpoints %.0f um, %zu cycles stopped\n", min_self,
              min_exact, stuck_by_self);
  EXPECT_GE(min_self, k) << "the filter never accepts a setpoint within k of the machine itself";
  EXPECT_GE(min_exact, k) << "the exact geometry agrees";
  EXPECT_LE(min_exact, k + 50000) << "and the machine stopped near k, not far from it";
  EXPECT_GT(stuck_by_self, 100u) << "the operator kept pulling: the sticky stop held";

  const tools::sim::RunResult off = RunPull(false);
  double min_off = 1e300;
  for (const auto& s : off.trace.samples) {
    EXPECT_EQ(s.telemetry.self_pair, core::kNoSelfPair);
    EXPECT_EQ(s.telemetry.self_clearance_um, INT32_MAX);
    min_off = std::min(min_off, ExactSelf(closed_loop::FreeTables().view, s.telemetry.setpoint));
  }
  EXPECT_LT(min_off, k) << "without the pairs the same pull goes within k of the machine";
}

}  // namespace
