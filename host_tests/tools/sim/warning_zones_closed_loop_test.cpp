// Warning zones in closed loop: the corner dig on the synthetic corner
// tables with a 20 cm warning band. Every cycle's zones are those of its
// telemetry clearances; the controller's incursion log (its INC lines)
// matches the telemetry cycle for cycle: its window, worst zone, minimum
// clearance and duration. The band changes no decision of the filter: the
// setpoints and outcomes are those of the run without it.
#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "core/cycle/warning_zones.hpp"
#include "test_tables.hpp"
#include "tools/common/incursion_line.hpp"
#include "host_tests/tools/sim/closed_loop_dig.hpp"
#include "tools/sim/run_report.hpp"
#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"

namespace {

tools::sim::RunResult Dig(double band_m) {
  return closed_loop::Run(closed_loop::CornerTables(), "corner_test.json",
                          [&](tools::sim::Scenario& s) { s.warning_band_m = band_m; });
}

TEST(WarningZonesClosedLoop, TheIncursionLogMatchesTheTelemetryAndNoDecisionChanges) {
  constexpr std::int32_t kBandUm = 200000;
  const tools::sim::RunResult on = Dig(0.2);
  const tools::sim::RunResult off = Dig(0);
  ASSERT_TRUE(on.tables_valid) << on.tables_error;
  const auto& samples = on.trace.samples;
  ASSERT_EQ(samples.size(), off.trace.samples.size());
  const std::int32_t k_um = static_cast<std::int32_t>(on.trace.k_m * 1e6 + 0.5);

  std::size_t warning_cycles = 0;
  for (std::size_t c = 0; c < samples.size(); ++c) {
    const core::TelemetryRecord& t = samples[c].telemetry;
    const core::TelemetryRecord& u = off.trace.samples[c].telemetry;
    ASSERT_EQ(t.setpoint, u.setpoint) << "cycle " << c;
    ASSERT_EQ(t.outcome, u.outcome) << "cycle " << c;
    ASSERT_EQ(t.fault, core::FaultCode::kNone) << "cycle " << c;
    for (std::uint32_t l = 0; l < core::kMaxLinks; ++l) {
      ASSERT_EQ(core::LinkZone(t.link_zones, l), core::ClassifyZone(t.link_clearance_um[l], k_um, kBandUm)) << c;
      ASSERT_NE(core::LinkZone(u.link_zones, l), core::Zone::kWarning) << "w = 0 has no warning zone: " << c;
      warning_cycles += core::LinkZone(t.link_zones, l) == core::Zone::kWarning ? 1 : 0;
    }
  }
  EXPECT_GT(warning_cycles, 20u) << "the dig passes through the warning band";

  const std::vector<tools::IncursionRecord> log = tools::ParseIncursionLines(on.trace.zone_lines, "run");
  ASSERT_FALSE(log.empty());
  bool bucket = false;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const tools::IncursionRecord& e = log[i];
    EXPECT_EQ(e.sequence, i);
    EXPECT_EQ(e.lost, 0u);
    bucket = bucket || e.link == core::kLinkBucket;
    ASSERT_GE(e.cycles, 1u);
    ASSERT_LE(e.start_cycle + e.cycles, samples.size());
    if (e.start_cycle > 0) {
      ASSERT_EQ(core::LinkZone(samples[e.start_cycle - 1].telemetry.link_zones, e.link), core::Zone::kClear) << i;
    }
    std::int32_t least = INT32_MAX;
    core::Zone worst = core::Zone::kClear;
    for (std::uint64_t c = e.start_cycle; c < e.start_cycle + e.cycles; ++c) {
      const core::TelemetryRecord& t = samples[c].telemetry;
      const core::Zone z = core::LinkZone(t.link_zones, e.link);
      ASSERT_NE(z, core::Zone::kClear) << "entry " << i << " cycle " << c;
      least = std::min(least, t.link_clearance_um[e.link]);
      worst = std::max(worst, z);
    }
    EXPECT_EQ(e.min_clearance_um, least) << i;
    EXPECT_EQ(e.zone, core::ZoneName(worst)) << i;
    EXPECT_EQ(samples[e.min_cycle].telemetry.link_clearance_um[e.link], least) << i;
    EXPECT_EQ(e.min_outcome, core::FilterOutcomeName(samples[e.min_cycle].telemetry.outcome)) << i;
    EXPECT_EQ(e.start_time_us, samples[e.start_cycle].telemetry.time_us) << i;
    if (!e.open) {
      const core::TelemetryRecord& back = samples[e.start_cycle + e.cycles].telemetry;
      EXPECT_EQ(core::LinkZone(back.link_zones, e.link), core::Zone::kClear) << i;
      EXPECT_EQ(e.duration_us, back.time_us - samples[e.start_cycle].telemetry.time_us) << i;
    }
    if (e.zone == "warning") {
      EXPECT_GT(e.min_clearance_um, k_um) << i;
    } else {
      EXPECT_LE(e.min_clearance_um, k_um) << i;
    }
  }
  EXPECT_TRUE(bucket) << "the bucket's approach is logged";
  // The simulator's report summarises the same log.
  tools::sim::ReportOptions options;
  options.quiet = true;
  const tools::sim::RunReport report = tools::sim::ReportRun(on, options);
  EXPECT_EQ(report.incursions.size(), log.size());
  EXPECT_NE(report.text.find("warning zones (w = 20.0 cm): " + std::to_string(log.size()) + " incursions"),
            std::string::npos)
      << report.text;
  const nlohmann::json summary = nlohmann::json::parse(report.json);
  EXPECT_EQ(summary["warning_zones"]["incursions"].size(), log.size());
  EXPECT_EQ(summary["warning_zones"]["incursions"][0]["zone"], log[0].zone);
  // The lamp followed the worst zone: an OUT line for each change, and the first at cycle 0.
  std::size_t changes = 0;
  core::Zone last = core::Zone::kUnknown;
  for (std::size_t c = 0; c < samples.size(); ++c) {
    const core::Zone worst = core::WorstZone(samples[c].telemetry.link_zones);
    changes += (c == 0 || worst != last) ? 1 : 0;
    last = worst;
  }
  EXPECT_EQ(changes,
            static_cast<std::size_t>(std::count_if(on.trace.zone_lines.begin(), on.trace.zone_lines.end(),
                                                   [](const std::string& l) { return l.rfind("OUT ", 0) == 0; })));
}

}  // namespace
