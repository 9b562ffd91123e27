// The controller in closed loop: the firmware's own loop against the host
// HAL's simulated excavator, on synthetic corner-stencil tables.
#include <gtest/gtest.h>

#include <cmath>

#include "core/kinematics/excavator_kinematics.hpp"
#include "test_tables.hpp"
#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"

namespace {

constexpr double kWallX = 8.0, kFloorZ = -1.8, kStartX = 4.0;

struct Fixture {
  test_support::TestTables tables;
  tools::sim::Scenario scenario;
};

const Fixture& Corner() {
  static const Fixture f{
      test_support::MakeTables(test_support::TestContents({}, test_support::CornerStencil(kWallX, kFloorZ, kStartX))),
      tools::sim::LoadScenario(STICKSLIP_SIM_TEST_DATA "/corner_test.json")};
  return f;
}

tools::sim::RunResult RunCorner(std::uint64_t seed, double direction_deg = 0, double magnitude = 0) {
  tools::sim::Scenario s = Corner().scenario;
  s.error.direction_deg = direction_deg;
  s.error.magnitude = magnitude;
  tools::sim::RunInputs in;
  in.image = Corner().tables.Bytes();
  in.script = tools::sim::CompileRunScript(s, test_support::kTestMachineId, 0, seed);
  in.scenario_name = s.name;
  in.period_s = s.period_s;
  in.collect_tlm = true;
  return tools::sim::RunSimulation(in);
}

// Exact distance from a world sphere centre to the corner stencil, minus r.
double TrueSphereClearance(const core::PoseUm& pose, const core::SphereUm& s) {
  const core::Vec3Um c = core::Apply(pose, s.centre_um);
  return test_support::CornerStencil(kWallX, kFloorZ, kStartX)(c.x * 1e-6, c.y * 1e-6, c.z * 1e-6) - s.radius_um * 1e-6;
}

TEST(ClosedLoop, CornerDigSlidesAndNeverComesWithinKOfTheStencil) {
  const tools::sim::RunResult r = RunCorner(1);
  ASSERT_TRUE(r.tables_valid) << r.tables_error;
  ASSERT_EQ(r.trace.samples.size(), 1800u);
  std::size_t slid = 0;
  double min_true = 1e9, min_bucket_true = 1e9;
  double deepest_teeth = 1e9;
  for (const auto& s : r.trace.samples) {
    EXPECT_EQ(s.telemetry.fault, core::FaultCode::kNone) << "cycle " << s.telemetry.cycle;
    if (s.telemetry.outcome == core::FilterOutcome::kSlid) ++slid;
    // The controller's own estimate at the setpoint never drops below k.
    EXPECT_GE(s.telemetry.manipulator_clearance_um, 100000) << "cycle " << s.telemetry.cycle;
    const core::ExcavatorPoses poses = core::ForwardKinematics(r.trace.params, s.actual);
    for (std::size_t l = 0; l < r.trace.link_spheres.size(); ++l) {
      for (const auto& sphere : r.trace.link_spheres[l]) {
        const double c = TrueSphereClearance(poses.link[l], sphere);
        min_true = std::min(min_true, c);
        if (l == core::kLinkBucket) min_bucket_true = std::min(min_bucket_true, c);
      }
    }
    deepest_teeth = std::min(deepest_teeth, s.teeth_m.z);
  }
  // It slid along the stencil for a good part of phases b and c.
  EXPECT_GT(slid, 300u);
  // Exact geometry: the true clearance of every sphere stays above k (the
  // estimate is conservative, so the true value is larger still).
  EXPECT_GE(min_true, 0.1);
  // ...but the bucket got close: the slack is bounded by the error budget.
  EXPECT_LT(min_bucket_true, 0.1 + 2 * 0.13 + 0.016 + 0.05);
  // The teeth went down towards the floor, and never below it.
  EXPECT_LT(deepest_teeth, kFloorZ + 0.8);
  EXPECT_GT(deepest_teeth, kFloorZ);
}

TEST(ClosedLoop, SameInputsGiveBitIdenticalTelemetry) {
  const auto a = RunCorner(5, 30, 0.5);
  const auto b = RunCorner(5, 30, 0.5);
  ASSERT_EQ(a.tlm_lines.size(), b.tlm_lines.size());
  EXPECT_EQ(a.tlm_lines, b.tlm_lines);
  const auto c = RunCorner(6, 30, 0.5);
  EXPECT_NE(a.tlm_lines, c.tlm_lines);  // the seed matters: the test could fail
}

}  // namespace
