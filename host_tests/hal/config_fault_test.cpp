// A configuration the controller cannot run with, through the firmware loop
// on the host HAL: its own fault (not "tables invalid"), its own message on
// the log, and a machine held for the whole run.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/cycle/controller.hpp"
#include "test_tables.hpp"
#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"

namespace {

TEST(ConfigFault, AnOutOfRangeKHoldsTheMachineWithItsOwnMessage) {
  tools::sim::Scenario s;
  s.name = "config";
  s.path = "config (test)";
  tools::sim::Phase out;
  out.name = "out";
  out.duration_s = 0.2;
  out.reach = 1.0;
  s.phases.push_back(out);
  const test_support::TestTables tables =
      test_support::MakeTables(test_support::TestContents({}, [](double, double, double z) { return z + 4.9; }));
  tools::sim::RunInputs in;
  in.image = tables.Bytes();
  in.script = tools::sim::CompileRunScript(s, test_support::kTestMachineId, 0);
  in.period_s = s.period_s;
  in.k_override_um = 6000000;  // 6 m: above the 5 m any k may be
  const tools::sim::RunResult r = tools::sim::RunSimulation(in);
  EXPECT_TRUE(r.tables_valid) << r.tables_error;  // the tables are fine
  EXPECT_EQ(r.controller_exit, 1);
  const auto& log = r.trace.log;
  EXPECT_NE(std::find_if(log.begin(), log.end(),
                         [](const std::string& l) {
                           return l.rfind("CONFIG REJECTED: k_out_of_range", 0) == 0 &&
                                  l.find("motion disabled") != std::string::npos;
                         }),
            log.end());
  EXPECT_EQ(std::count_if(log.begin(), log.end(),
                          [](const std::string& l) { return l.find("TABLES REJECTED") != std::string::npos; }),
            0);
  ASSERT_EQ(r.trace.samples.size(), 20u);
  for (const auto& sample : r.trace.samples) {
    EXPECT_EQ(sample.telemetry.fault, core::FaultCode::kConfigInvalid);
    EXPECT_EQ(sample.telemetry.status, core::CycleStatus::kSafeState);
    EXPECT_EQ(sample.telemetry.setpoint, sample.telemetry.measured);  // held
  }
}

}  // namespace
