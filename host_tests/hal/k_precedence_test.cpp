// The minimum clearance k a run uses, end to end through the firmware loop
// and the host HAL: the run script's (from the scenario or --k) first, then
// the table image's suggestion, then the controller's default, and a k that
// changes the outcome: at 0.5 m the bucket stops where at 0.1 m it goes on.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/cycle/controller.hpp"
#include "hal/host/host_backend.hpp"
#include "test_tables.hpp"
#include "tools/sim/run_report.hpp"
#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"

namespace {

// Down onto the corner stencil's floor (z = -1.8 m) from the usual start.
tools::sim::Scenario Descent(double k_m) {
  tools::sim::Scenario s;
  s.name = "descent";
  s.path = "descent (test)";
  s.k_m = k_m;
  s.initial_joints_deg[0] = 0;
  s.initial_joints_deg[1] = 20;
  s.initial_joints_deg[2] = -100;
  s.initial_joints_deg[3] = -10;
  tools::sim::Phase down;
  down.name = "reach out and down";
  down.duration_s = 6;
  down.reach = 0.5;
  down.lift = -0.8;
  s.phases.push_back(down);
  return s;
}

test_support::TestTables Tables(double suggested_k_m) {
  tools::ImageContents c = test_support::TestContents({}, test_support::CornerStencil(8.0, -1.8, 4.0));
  c.suggested_k_um = static_cast<std::int32_t>(suggested_k_m * 1e6);
  return test_support::MakeTables(c);
}

struct Outcome {
  tools::sim::RunResult result;
  std::int32_t min_clearance_um = 0;
  std::size_t intervened = 0;  // cycles the filter stuck or slid
};

Outcome Simulate(const test_support::TestTables& tables, const tools::sim::Scenario& s, std::int32_t cli_k_um = 0) {
  tools::sim::RunInputs in;
  in.image = tables.Bytes();
  in.script = tools::sim::CompileRunScript(s, test_support::kTestMachineId, cli_k_um);
  in.scenario_name = s.name;
  in.period_s = s.period_s;
  Outcome r{tools::sim::RunSimulation(in)};
  r.min_clearance_um = INT32_MAX;
  for (const auto& sample : r.result.trace.samples) {
    r.min_clearance_um = std::min(r.min_clearance_um, sample.telemetry.manipulator_clearance_um);
    if (sample.telemetry.outcome != core::FilterOutcome::kFree) ++r.intervened;
  }
  return r;
}

bool Logged(const tools::sim::RunResult& r, const std::string& text) {
  return std::any_of(r.trace.log.begin(), r.trace.log.end(),
                     [&](const std::string& line) { return line.find(text) != std::string::npos; });
}

TEST(ClearanceK, PrecedenceIsRequestThenImageThenDefault) {
  core::ControllerConfig c = core::DefaultControllerConfig();
  EXPECT_EQ(core::ApplyClearanceK(c, 250000, 300000), core::KSource::kRequested);
  EXPECT_EQ(c.k_um, 250000);
  EXPECT_EQ(core::ApplyClearanceK(c, core::kKNotRequested, 300000), core::KSource::kImageSuggestion);
  EXPECT_EQ(c.k_um, 300000);
  EXPECT_EQ(core::ApplyClearanceK(c, core::kKNotRequested, 0), core::KSource::kDefault);
  EXPECT_EQ(c.k_um, core::kDefaultKUm);
  EXPECT_EQ(core::ApplyClearanceK(c, -5, -7), core::KSource::kDefault);  // no negative k, ever
  EXPECT_EQ(c.k_um, core::kDefaultKUm);
  // A small k tightens the no-tunnelling step below it.
  c = core::DefaultControllerConfig();
  core::ApplyClearanceK(c, 0, 40000);
  EXPECT_EQ(c.k_um, 40000);
  EXPECT_LE(c.max_sphere_step_um, c.k_um);
  EXPECT_GT(c.max_sphere_step_um, 0);
}

TEST(ClearanceK, TheScenarioKStopsTheBucketWhereTheDefaultDoesNot) {
  const test_support::TestTables tables = Tables(0.1);
  const Outcome far = Simulate(tables, Descent(0.5));
  const Outcome near = Simulate(tables, Descent(0.1));
  ASSERT_TRUE(far.result.tables_valid) << far.result.tables_error;
  ASSERT_TRUE(near.result.tables_valid) << near.result.tables_error;
  // The run used the scenario's k, and says so.
  EXPECT_DOUBLE_EQ(far.result.trace.k_m, 0.5);
  EXPECT_DOUBLE_EQ(near.result.trace.k_m, 0.1);
  EXPECT_EQ(hal::host::EffectiveConfig().k_um, 100000);  // the last run's
  EXPECT_TRUE(Logged(far.result, "clearance k 500000 um from the run script")) << far.result.trace.log.size();
  EXPECT_TRUE(Logged(near.result, "clearance k 100000 um from the run script"));
  const tools::sim::RunReport report = tools::sim::ReportRun(far.result, {"", "", true, false, 0});
  EXPECT_NE(report.text.find("k = 50.0 cm"), std::string::npos) << report.text;
  // At 0.5 m the filter stops the descent half a metre above the floor...
  EXPECT_GE(far.min_clearance_um, 500000);
  EXPECT_GT(far.intervened, 0u);
  // ...where at 0.1 m the bucket goes on down.
  EXPECT_LT(near.min_clearance_um, 400000);
  EXPECT_GE(near.min_clearance_um, 100000);
}

TEST(ClearanceK, WithoutARequestTheImageSuggestionDecides) {
  const Outcome suggested = Simulate(Tables(0.5), Descent(0));
  ASSERT_TRUE(suggested.result.tables_valid) << suggested.result.tables_error;
  EXPECT_DOUBLE_EQ(suggested.result.trace.k_m, 0.5);
  EXPECT_EQ(hal::host::EffectiveKSource(), core::KSource::kImageSuggestion);
  EXPECT_TRUE(Logged(suggested.result, "clearance k 500000 um from the table image's suggestion"));
  EXPECT_GE(suggested.min_clearance_um, 500000);
  // No suggestion in the image: the controller's default.
  const Outcome fallback = Simulate(Tables(0), Descent(0));
  EXPECT_DOUBLE_EQ(fallback.result.trace.k_m, 0.1);
  EXPECT_EQ(hal::host::EffectiveKSource(), core::KSource::kDefault);
  EXPECT_TRUE(Logged(fallback.result, "clearance k 100000 um from the controller default"));
  // The command line's k (stickslip-sim --k) beats the scenario's.
  const Outcome cli = Simulate(Tables(0.1), Descent(0.1), 500000);
  EXPECT_DOUBLE_EQ(cli.result.trace.k_m, 0.5);
  EXPECT_GE(cli.min_clearance_um, 500000);
}

}  // namespace
