// A buried pipe in closed loop: the corner dig on the synthetic corner, with
// a pipe laid across the path the bucket takes without it (through the
// bucket's spheres at the middle of the run). With the pipe in the tables the
// bucket, slippery against the stencil, stops at k from the pipe and never
// slides along it: the exact distance of every link's spheres to the pipe,
// computed here in double at every setpoint, never goes below k, and comes
// within a few cm of it. Without it the same run goes through the pipe.
#include <gtest/gtest.h>

#include <cmath>

#include "core/kinematics/excavator_kinematics.hpp"
#include "host_tests/tools/sim/closed_loop_dig.hpp"
#include "test_tables.hpp"

namespace {

constexpr std::int32_t kK = 100000;

double SegmentDistance(const core::Vec3Um& p, const core::CapsuleUm& c) {
  const double d[3] = {static_cast<double>(c.b_um.x) - c.a_um.x, static_cast<double>(c.b_um.y) - c.a_um.y,
                       static_cast<double>(c.b_um.z) - c.a_um.z};
  const double w[3] = {static_cast<double>(p.x) - c.a_um.x, static_cast<double>(p.y) - c.a_um.y,
                       static_cast<double>(p.z) - c.a_um.z};
  const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double t = std::clamp((w[0] * d[0] + w[1] * d[1] + w[2] * d[2]) / dd, 0.0, 1.0);
  return std::hypot(w[0] - t * d[0], w[1] - t * d[1], w[2] - t * d[2]);
}

// The least exact clearance of any sphere of the machine at joints q to the pipe.
double ExactPipeClearance(const core::TablesView& t, const core::JointAngles& q, const core::CapsuleUm& pipe) {
  const core::ExcavatorPoses fk = core::ForwardKinematics(t.kinematics, q);
  double best = 1e300;
  for (std::uint32_t l = 0; l < t.model.link_count; ++l) {
    const core::LinkModel& link = t.model.links[l];
    for (std::uint32_t s = 0; s < link.sphere_count; ++s) {
      const core::Vec3Um c = core::Apply(fk.link[l], link.spheres[s].centre_um);
      best = std::min(best, SegmentDistance(c, pipe) - link.spheres[s].radius_um - pipe.radius_um);
    }
  }
  return best;
}

// A pipe of 12 cm radius along y through the bucket's first sphere at the
// middle setpoint of the run without it.
core::CapsuleUm PipeAcrossThePath(const tools::sim::RunResult& free_run) {
  const core::TablesView& t = closed_loop::CornerTables().view;
  const auto& samples = free_run.trace.samples;
  const core::JointAngles q = samples[samples.size() / 2].telemetry.setpoint;
  const core::ExcavatorPoses fk = core::ForwardKinematics(t.kinematics, q);
  const core::Vec3Um c = core::Apply(fk.link[core::kLinkBucket], t.model.links[core::kLinkBucket].spheres[0].centre_um);
  return {{c.x, c.y - 3000000, c.z}, {c.x, c.y + 3000000, c.z}, 120000};
}

TEST(UtilityClosedLoop, TheBucketStopsAtKFromAPipeAcrossItsPath) {
  const tools::sim::RunResult without =
      closed_loop::Run(closed_loop::CornerTables(), "corner_test.json", [](tools::sim::Scenario&) {});
  ASSERT_TRUE(without.tables_valid) << without.tables_error;
  ASSERT_GT(without.trace.samples.size(), 100u);
  const core::CapsuleUm pipe = PipeAcrossThePath(without);
  double min_without = 1e300;
  for (const auto& s : without.trace.samples) {
    min_without =
        std::min(min_without, ExactPipeClearance(closed_loop::CornerTables().view, s.telemetry.setpoint, pipe));
  }
  EXPECT_LT(min_without, 0) << "without the pipe in the tables the run goes through where it lies";

  tools::ImageContents contents = test_support::TestContents({}, test_support::CornerStencil(8.0, -1.8, 4.0));
  contents.utilities = {pipe};
  const test_support::TestTables with_pipe = test_support::MakeTables(contents);
  ASSERT_EQ(with_pipe.view.info.utility_count, 1u);
  const tools::sim::RunResult with = closed_loop::Run(with_pipe, "corner_test.json", [](tools::sim::Scenario&) {});
  ASSERT_TRUE(with.tables_valid) << with.tables_error;
  double min_with = 1e300;
  std::size_t stopped_at_pipe = 0, slid = 0;
  for (const auto& s : with.trace.samples) {
    const core::TelemetryRecord& t = s.telemetry;
    ASSERT_EQ(t.fault, core::FaultCode::kNone) << t.cycle;
    const double exact = ExactPipeClearance(with_pipe.view, t.setpoint, pipe);
    min_with = std::min(min_with, exact);
    // The telemetry's clearance covers the pipe: never above the exact value.
    ASSERT_LE(t.manipulator_clearance_um, exact + 1) << t.cycle;
    stopped_at_pipe += t.outcome == core::FilterOutcome::kStuck && exact < kK + 30000;
    slid += core::IsSlide(t.outcome);
  }
  std::printf("pipe: exact clearance min %.0f um with it, %.0f um without; %zu cycles stopped at it, %zu slid\n",
              min_with, min_without, stopped_at_pipe, slid);
  EXPECT_GE(min_with, kK) << "no setpoint within k of the pipe";
  EXPECT_LE(min_with, kK + 40000) << "and the machine reached it";
  EXPECT_GT(stopped_at_pipe, 50u) << "sticky: the operator kept pushing and the stop held";
  EXPECT_GT(slid, 50u) << "the bucket still slid along the stencil elsewhere";
}

}  // namespace
