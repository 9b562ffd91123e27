// Tables the image parser accepts but the controller cannot drive an
// excavator with (a model-only image, without kinematics), through the
// firmware loop on the host HAL: refused at boot with their own message, not
// the configuration's, and a machine held for the whole run.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/cycle/controller.hpp"
#include "test_tables.hpp"
#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"

namespace {

TEST(TablesFault, TablesWithoutKinematicsHoldTheMachineWithTheirOwnMessage) {
  tools::sim::Scenario s;
  s.name = "no kinematics";
  s.path = "no kinematics (test)";
  tools::sim::Phase out;
  out.name = "out";
  out.duration_s = 0.2;
  out.reach = 1.0;
  s.phases.push_back(out);
  tools::ImageContents contents = test_support::TestContents({}, [](double, double, double z) { return z + 4.9; });
  contents.kinematics.reset();
  const test_support::TestTables tables = test_support::MakeTables(contents);
  ASSERT_FALSE(tables.view.has_kinematics);  // the parser accepts it
  tools::sim::RunInputs in;
  in.image = tables.Bytes();
  in.script = tools::sim::CompileRunScript(s, test_support::kTestMachineId, 0);
  in.period_s = s.period_s;
  const tools::sim::RunResult r = tools::sim::RunSimulation(in);
  EXPECT_FALSE(r.tables_valid);  // the controller's verdict, from its log
  EXPECT_EQ(r.tables_error, "no excavator kinematics or wrong link count; motion disabled");
  EXPECT_EQ(r.controller_exit, 1);
  const auto& log = r.trace.log;
  EXPECT_EQ(std::count(log.begin(), log.end(),
                       "TABLES REJECTED: no excavator kinematics or wrong link count; motion disabled"),
            1);
  EXPECT_EQ(std::count_if(log.begin(), log.end(),
                          [](const std::string& l) { return l.find("CONFIG REJECTED") != std::string::npos; }),
            0);
  ASSERT_EQ(r.trace.samples.size(), 20u);
  for (const auto& sample : r.trace.samples) {
    EXPECT_EQ(sample.telemetry.fault, core::FaultCode::kTablesInvalid);
    EXPECT_EQ(sample.telemetry.status, core::CycleStatus::kSafeState);
    EXPECT_EQ(sample.telemetry.setpoint, sample.telemetry.measured);  // held
    EXPECT_EQ(sample.telemetry.voxel_reads, 0u);
  }
}

}  // namespace
