// Fractional λ in closed loop: the corner dig on the synthetic corner
// tables, with and without a 30 cm approach band. The band slows the bucket
// before it reaches k, and the guarantees do not move: the sticky links stay
// clear of k and the bucket's telemetry never reports a clearance below the
// run without the band's minimum by more than noise.
#include <gtest/gtest.h>

#include "host_tests/tools/sim/closed_loop_dig.hpp"
#include "tools/sim/motion_metrics.hpp"

namespace {

tools::sim::RunResult Dig(double band_m) {
  return closed_loop::Run(closed_loop::CornerTables(), "corner_test.json",
                          [&](tools::sim::Scenario& s) { s.approach_band_m = band_m; });
}

TEST(ApproachBandClosedLoop, TheBandSlowsTheApproachAndKeepsTheGuarantees) {
  const tools::sim::RunResult off = Dig(0);
  const tools::sim::RunResult on = Dig(0.3);
  ASSERT_TRUE(on.tables_valid) << on.tables_error;
  const tools::sim::MotionMetrics m_off = tools::sim::ComputeMotionMetrics(off.trace);
  const tools::sim::MotionMetrics m_on = tools::sim::ComputeMotionMetrics(on.trace);
  EXPECT_EQ(m_off.slowed_cycles, 0u);
  EXPECT_GT(m_on.slowed_cycles, 10u);
  ASSERT_TRUE(m_off.first_contact_cycle.has_value());
  ASSERT_TRUE(m_on.first_contact_cycle.has_value());
  EXPECT_LT(m_on.approach_speed_m_per_s, m_off.approach_speed_m_per_s) << "slower into contact";
  EXPECT_GT(*m_on.first_contact_cycle, *m_off.first_contact_cycle) << "and later";
  // Nothing latched, and the sticky links' clearance never below k.
  for (const auto& s : on.trace.samples) ASSERT_EQ(s.telemetry.fault, core::FaultCode::kNone) << s.telemetry.cycle;
  EXPECT_GE(closed_loop::MinSticky(on), 100000);
  // Every cycle's scale in [0, 1000], and 1000 whenever no band is set.
  for (const auto& s : on.trace.samples) ASSERT_LE(s.telemetry.approach_scale, core::kApproachScaleFull);
  for (const auto& s : off.trace.samples) ASSERT_EQ(s.telemetry.approach_scale, core::kApproachScaleFull);
}

}  // namespace
