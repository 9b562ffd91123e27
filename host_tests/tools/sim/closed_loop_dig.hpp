// The closed-loop tests' common set-up: a scenario from host_tests/tools/sim/data,
// adjusted by the test, compiled to a run script and run by the simulator on
// the synthetic test tables.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>

#include "test_tables.hpp"
#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"

namespace closed_loop {

// The synthetic corner stencil the digs run against.
inline const test_support::TestTables& CornerTables() {
  static const auto t =
      test_support::MakeTables(test_support::TestContents({}, test_support::CornerStencil(8.0, -1.8, 4.0)));
  return t;
}

// No obstacle within reach: the ground 20 m down.
inline const test_support::TestTables& FreeTables() {
  static const auto t =
      test_support::MakeTables(test_support::TestContents({}, [](double, double, double z) { return z + 20.0; }));
  return t;
}

// Runs the scenario `file` (in the tests' data folder) after `adjust`.
template <typename Adjust>
tools::sim::RunResult Run(const test_support::TestTables& tables, const std::string& file, Adjust adjust) {
  tools::sim::Scenario s = tools::sim::LoadScenario(std::string(STICKSLIP_SIM_TEST_DATA "/") + file);
  adjust(s);
  tools::sim::RunInputs in;
  in.image = tables.Bytes();
  in.script = tools::sim::CompileRunScript(s, test_support::kTestMachineId, 0, 1);
  in.scenario_name = s.name;
  in.period_s = s.period_s;
  return tools::sim::RunSimulation(in);
}

// The sticky links' (all but the bucket) smallest telemetry clearance, µm.
inline std::int32_t MinSticky(const tools::sim::RunResult& r) {
  std::int32_t m = INT32_MAX;
  for (const auto& s : r.trace.samples) {
    for (std::uint32_t l = 0; l < core::kLinkBucket; ++l) m = std::min(m, s.telemetry.link_clearance_um[l]);
  }
  return m;
}

}  // namespace closed_loop
