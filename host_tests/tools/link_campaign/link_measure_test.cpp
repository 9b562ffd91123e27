#include <gtest/gtest.h>

#include <cstdint>

#include "tools/link_campaign/loss_phases.hpp"
#include "tools/link_campaign/lossy_digs.hpp"

namespace tools::link_campaign {
namespace {

constexpr std::uint32_t kPeriodUs = 10000;
constexpr std::uint32_t kTimeoutUs = 200000;

// A run of `cycles` cycles whose good frames arrive every other cycle up to
// `last_good` (arriving 3 ms before that cycle), then none; from `trip` on
// it holds in safe state with `fault`.
StationRun Synthetic(std::uint32_t cycles, std::uint32_t last_good, std::uint32_t trip,
                     core::FaultCode fault = core::FaultCode::kLinkTimeout) {
  StationRun run;
  run.result.tables_valid = true;
  std::uint32_t good = 0, sequence = 0;
  for (std::uint32_t c = 0; c < cycles; ++c) {
    sim::TraceSample s;
    s.telemetry = {};
    s.telemetry.cycle = c;
    s.telemetry.time_us = std::uint64_t{c} * kPeriodUs;
    if (c <= last_good && c % 2 == 0) {
      ++good;
      ++sequence;
      run.deliveries.push_back({sequence, std::int64_t{c} * kPeriodUs - 8000, std::int64_t{c} * kPeriodUs - 3000, c});
    }
    s.telemetry.link.counters.good = good;
    s.telemetry.link.last_sequence = sequence;
    const bool held = c >= trip;
    s.actual.q[1].raw = held ? static_cast<std::int32_t>(trip) * 1000 : static_cast<std::int32_t>(c) * 1000;
    s.telemetry.measured = s.actual;
    s.telemetry.setpoint = s.actual;
    if (!held) s.telemetry.setpoint.q[1].raw += 500;  // moving: the setpoint leads
    s.telemetry.status = held ? core::CycleStatus::kSafeState : core::CycleStatus::kRunning;
    s.telemetry.fault = held ? fault : core::FaultCode::kNone;
    run.result.trace.samples.push_back(s);
  }
  return run;
}

TEST(LossPhaseMeasure, ATripTwentyCyclesAfterTheLastGoodFrameIsWithinTheBound) {
  const PhaseRun r = MeasureLossRun(Synthetic(80, 40, 60), kTimeoutUs, kPeriodUs, 395000);
  EXPECT_EQ(r.failure, "");
  EXPECT_EQ(r.last_good_cycle, 40u);
  EXPECT_EQ(r.last_sequence, 21u);
  EXPECT_EQ(r.trip_cycle, 60);
  EXPECT_EQ(r.receipt_to_trip_us, 200000);
  EXPECT_EQ(r.arrival_to_trip_us, 203000);
  EXPECT_EQ(r.outage_to_trip_us, 205000);
  EXPECT_TRUE(r.held);
  EXPECT_EQ(r.held_cycles, 20u);
}

TEST(LossPhaseMeasure, ALateOrEarlyTripFails) {
  EXPECT_NE(MeasureLossRun(Synthetic(80, 40, 62), kTimeoutUs, kPeriodUs, 0).failure, "");
  EXPECT_NE(MeasureLossRun(Synthetic(80, 40, 59), kTimeoutUs, kPeriodUs, 0).failure, "");
}

TEST(LossPhaseMeasure, AnotherFaultOrNoTripFails) {
  const PhaseRun other = MeasureLossRun(Synthetic(80, 40, 60, core::FaultCode::kSensorFault), kTimeoutUs, kPeriodUs, 0);
  EXPECT_NE(other.failure.find("sensor_fault"), std::string::npos) << other.failure;
  const PhaseRun none = MeasureLossRun(Synthetic(50, 40, 1000), kTimeoutUs, kPeriodUs, 0);
  EXPECT_NE(none.failure.find("no safe state"), std::string::npos) << none.failure;
  EXPECT_EQ(none.trip_cycle, -1);
}

TEST(LossPhaseMeasure, ASetpointThatMovesAfterTheTripFails) {
  StationRun run = Synthetic(80, 40, 60);
  run.result.trace.samples[70].telemetry.setpoint.q[2].raw += 1;
  const PhaseRun r = MeasureLossRun(run, kTimeoutUs, kPeriodUs, 0);
  EXPECT_FALSE(r.held);
  EXPECT_NE(r.failure.find("cycle 70"), std::string::npos) << r.failure;
  run = Synthetic(80, 40, 60);
  run.result.trace.samples[75].actual.q[0].raw += 1;
  run.result.trace.samples[75].telemetry.measured = run.result.trace.samples[75].actual;
  run.result.trace.samples[75].telemetry.setpoint = run.result.trace.samples[75].actual;
  EXPECT_NE(MeasureLossRun(run, kTimeoutUs, kPeriodUs, 0).failure.find("plant moved"), std::string::npos);
}

TEST(LossyMeasure, CountsHeldCyclesAndTripsByFault) {
  StationRun run = Synthetic(80, 40, 60);
  run.result.trace.samples[10].telemetry.status = core::CycleStatus::kSafeState;
  run.result.trace.samples[10].telemetry.fault = core::FaultCode::kLinkDegraded;
  run.result.trace.samples[0].telemetry.status = core::CycleStatus::kSafeState;  // no frame yet
  run.result.trace.samples[0].telemetry.fault = core::FaultCode::kLinkTimeout;
  run.result.trace.samples[0].telemetry.link.counters.good = 0;
  LossyDig d;
  d.finish_s = 0.4;  // the script's part: the first 40 cycles
  MeasureLink(run, kPeriodUs * 1e-6, d);
  EXPECT_EQ(d.cycles, 80u);
  EXPECT_EQ(d.boot_trips, 1u);
  EXPECT_EQ(d.timeout_trips, 1u);
  EXPECT_EQ(d.degraded_trips, 1u);
  EXPECT_EQ(d.safe_state_cycles, 22u);
  EXPECT_DOUBLE_EQ(d.held_fraction, 0.5);  // 19 odd cycles and cycle 0 got no fresh frame
  EXPECT_EQ(d.counters.good, 21u);
}

TEST(StationRunTruncated, CutsThePhasesToTheGivenLength) {
  sim::Scenario s;
  s.phases = {{"a", 1.0, 0.5}, {"b", 2.0, -0.5}, {"c", 3.0}};
  const sim::Scenario t = Truncated(s, 2.5);
  ASSERT_EQ(t.phases.size(), 2u);
  EXPECT_DOUBLE_EQ(t.phases[1].duration_s, 1.5);
  const sim::Scenario longer = Truncated(s, 8.0);
  ASSERT_EQ(longer.phases.size(), 3u);
  EXPECT_DOUBLE_EQ(longer.phases[2].duration_s, 5.0);
}

}  // namespace
}  // namespace tools::link_campaign
