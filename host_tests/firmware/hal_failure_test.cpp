// What the firmware's loop does when a HAL call fails (the contract in
// hal/include/hal/hal.hpp), on the host HAL with its injected failures
// (hal::host::InjectedFailure) and the firmware test data's demo: 365
// cycles, the machine moving from cycle 20 on, an operator link loss in
// cycles 310..334 (timed out from 329) acknowledged at neutral from 340.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/cycle/cycle_types.hpp"
#include "core/cycle/telemetry_codec.hpp"
#include "firmware/controller_loop.hpp"
#include "hal/host/host_backend.hpp"
#include "tools/common/atomic_file.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;

struct LoopRun {
  std::vector<core::TelemetryRecord> tlm;
  std::vector<core::JointAngles> actual;  // the plant's true joints after each record
  std::vector<std::string> log;
  int exit_code = -1;
};

constexpr std::uint32_t kDemoCycles = 365;
constexpr std::uint32_t kMoving = 100;  // a cycle in which the bucket moves, long before any fault

// The demo, with `setup` applied to its run (the failures to inject).
template <typename Setup>
LoopRun RunDemo(Setup setup) {
  LoopRun r;
  hal::host::HostRun run;
  run.table_image = tools::ReadBinaryFile(STICKSLIP_FW_DATA_DIR "/demo.img");
  run.run_script = tools::ReadBinaryFile(STICKSLIP_FW_DATA_DIR "/demo.run");
  run.on_cycle = [&r](const core::TelemetryRecord& record, const core::JointAngles& actual) {
    r.tlm.push_back(record);
    r.actual.push_back(actual);
  };
  run.on_log = [&r](const std::string& line) { r.log.push_back(line); };
  setup(run);
  EXPECT_EQ(hal::host::Configure(run), core::Status::kOk) << hal::host::ConfigureError();
  r.exit_code = firmware::RunController();
  return r;
}

LoopRun CleanDemo() {
  return RunDemo([](hal::host::HostRun&) {});
}

int Logged(const LoopRun& r, const std::string& text) {
  int n = 0;
  for (const std::string& line : r.log) n += line.find(text) != std::string::npos ? 1 : 0;
  return n;
}

Bytes Encoded(const core::TelemetryRecord& record) {
  std::uint8_t b[core::kTelemetryBytes];
  core::EncodeTelemetry(record, b);
  return Bytes(b, b + core::kTelemetryBytes);
}

hal::host::InjectedFailure At(std::uint32_t cycle, std::uint32_t cycles = 1) {
  hal::host::InjectedFailure f;
  f.from_cycle = cycle;
  f.cycles = cycles;
  return f;
}

TEST(HalFailure, TheCleanDemoMovesAndEndsWithNoFault) {
  const LoopRun r = CleanDemo();
  ASSERT_EQ(r.tlm.size(), kDemoCycles);
  EXPECT_EQ(r.tlm[kMoving].fault, core::FaultCode::kNone);
  EXPECT_NE(Encoded(r.tlm[kMoving]), Encoded(r.tlm[kMoving + 1]));
  EXPECT_NE(r.actual[kMoving].q[1].raw, r.actual[kMoving + 20].q[1].raw) << "the boom does not move";
  EXPECT_EQ(r.exit_code, 0);
}

TEST(HalFailure, UnreadableJointsLatchASensorFault) {
  const LoopRun clean = CleanDemo();
  const LoopRun r = RunDemo([](hal::host::HostRun& run) { run.fail_read_joints = At(kMoving); });
  ASSERT_EQ(r.tlm.size(), kDemoCycles);
  EXPECT_EQ(Encoded(r.tlm[kMoving - 1]), Encoded(clean.tlm[kMoving - 1]));
  EXPECT_EQ(r.tlm[kMoving].fault, core::FaultCode::kSensorFault);
  EXPECT_EQ(r.tlm[kMoving].status, core::CycleStatus::kSafeState);
  // An operational fault: the demo's acknowledgement at neutral clears it.
  EXPECT_EQ(r.tlm.back().fault, core::FaultCode::kNone);
}

TEST(HalFailure, AFailedReceiveCountsAsCorruptionAndABurstDegradesTheLink) {
  // One failure: one corrupt frame, and the link carries on.
  const LoopRun one = RunDemo([](hal::host::HostRun& run) { run.fail_receive_operator = At(kMoving); });
  ASSERT_EQ(one.tlm.size(), kDemoCycles);
  EXPECT_EQ(one.tlm[kMoving - 1].link.counters.corruption, 0u);
  EXPECT_EQ(one.tlm[kMoving].link.counters.corruption, 1u);
  EXPECT_EQ(one.tlm[kMoving].link.state, core::link::LinkState::kOk);
  EXPECT_EQ(one.tlm[kMoving].fault, core::FaultCode::kNone);
  EXPECT_EQ(one.tlm[kMoving].link.last_good_age_us, 10000u);  // the last cycle's frame
  // Four in a row: more than 3 bad of the last 16, the link is degraded.
  const LoopRun burst = RunDemo([](hal::host::HostRun& run) { run.fail_receive_operator = At(kMoving, 4); });
  EXPECT_EQ(burst.tlm[kMoving + 2].fault, core::FaultCode::kNone);
  EXPECT_EQ(burst.tlm[kMoving + 3].link.state, core::link::LinkState::kDegraded);
  EXPECT_EQ(burst.tlm[kMoving + 3].fault, core::FaultCode::kLinkDegraded);
  EXPECT_EQ(burst.tlm[kMoving + 3].status, core::CycleStatus::kSafeState);
  EXPECT_EQ(burst.tlm.back().fault, core::FaultCode::kNone);  // the demo's acknowledgement at neutral clears it
}

TEST(HalFailure, TheDemosLinkLossTimesOutAfter200MsAndItsAcknowledgementClearsIt) {
  const LoopRun r = CleanDemo();
  ASSERT_EQ(r.tlm.size(), kDemoCycles);
  EXPECT_EQ(r.tlm[328].fault, core::FaultCode::kNone);  // 190 ms after the last good frame (cycle 309)
  EXPECT_EQ(r.tlm[328].link.last_good_age_us, 190000u);
  EXPECT_EQ(r.tlm[329].fault, core::FaultCode::kLinkTimeout);
  EXPECT_EQ(r.tlm[329].status, core::CycleStatus::kSafeState);
  EXPECT_EQ(r.tlm[335].link.state, core::link::LinkState::kOk);  // frames again, acknowledged off neutral
  EXPECT_EQ(r.tlm[335].link.counters.loss, 25u);
  EXPECT_EQ(r.tlm[339].fault, core::FaultCode::kLinkTimeout);
  EXPECT_EQ(r.tlm[340].fault, core::FaultCode::kNone);
}

TEST(HalFailure, AFailedSetpointWriteHoldsTheMachineForTheRestOfTheRun) {
  const LoopRun clean = CleanDemo();
  // One failed write, in one cycle; every later write would succeed.
  const LoopRun r = RunDemo([](hal::host::HostRun& run) { run.fail_write_setpoints = At(kMoving); });
  ASSERT_EQ(r.tlm.size(), kDemoCycles);
  EXPECT_EQ(Encoded(r.tlm[kMoving - 1]), Encoded(clean.tlm[kMoving - 1]));
  EXPECT_EQ(Logged(r, "FAULT setpoint write failed in cycle 100 (failed_precondition): safe state commanded"), 1);
  EXPECT_EQ(Logged(r, "latched as output_fault; motion disabled until restart"), 1);
  EXPECT_STREQ(core::FaultCodeName(core::FaultCode::kOutputFault), "output_fault");
  // From the cycle of the failure on, through the demo's acknowledgements.
  for (std::uint32_t c = kMoving; c < kDemoCycles; ++c) {
    EXPECT_EQ(r.tlm[c].fault, core::FaultCode::kOutputFault) << "cycle " << c;
    EXPECT_EQ(r.tlm[c].status, core::CycleStatus::kSafeState) << "cycle " << c;
  }
  // The setpoint never reached the plant: it holds where the last one left it.
  for (std::uint32_t c = kMoving + 1; c < kDemoCycles; ++c) {
    for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
      EXPECT_EQ(r.actual[c].q[j].raw, r.actual[kMoving].q[j].raw) << "cycle " << c << " joint " << j;
    }
  }
  EXPECT_EQ(r.exit_code, 1);
}

TEST(HalFailure, LostTelemetryIsCountedAndNeverStopsTheCycle) {
  const LoopRun clean = CleanDemo();
  const LoopRun r = RunDemo([](hal::host::HostRun& run) { run.fail_send_telemetry = At(40, 10); });
  ASSERT_EQ(r.tlm.size(), kDemoCycles - 10);
  // Every record that was sent is the clean run's, bit for bit: motion
  // never depends on the telemetry channel.
  for (std::size_t i = 0; i < r.tlm.size(); ++i) {
    const std::uint32_t c = r.tlm[i].cycle;
    EXPECT_TRUE(c < 40 || c >= 50) << "cycle " << c;
    EXPECT_EQ(Encoded(r.tlm[i]), Encoded(clean.tlm[c])) << "cycle " << c;
  }
  EXPECT_EQ(Logged(r, "telemetry lost in cycle 40 (failed_precondition); the cycle goes on"), 1);
  EXPECT_EQ(Logged(r, "telemetry lost"), 2);  // the first loss and the total, nothing per cycle
  EXPECT_EQ(Logged(r, "telemetry lost: 10 records not sent"), 1);
  EXPECT_EQ(r.exit_code, clean.exit_code);
}

TEST(HalFailure, AFailedInitHoldsTheMachine) {
  const LoopRun r = RunDemo([](hal::host::HostRun& run) { run.init_status = core::Status::kFailedPrecondition; });
  EXPECT_EQ(Logged(r, "hal init failed: motion disabled"), 1);
  ASSERT_EQ(r.tlm.size(), kDemoCycles);
  for (const core::TelemetryRecord& t : r.tlm) {
    EXPECT_EQ(t.fault, core::FaultCode::kConfigInvalid) << "cycle " << t.cycle;
    EXPECT_EQ(t.status, core::CycleStatus::kSafeState) << "cycle " << t.cycle;
  }
  EXPECT_EQ(r.exit_code, 1);
}

TEST(HalFailure, NoFailureCarriesOverToTheNextRun) {
  (void)RunDemo([](hal::host::HostRun& run) {
    run.fail_write_setpoints = At(kMoving);
    run.fail_send_telemetry = At(kMoving);
  });
  const LoopRun after = CleanDemo();
  EXPECT_EQ(after.tlm.size(), kDemoCycles);
  EXPECT_EQ(after.exit_code, 0);
  EXPECT_EQ(Logged(after, "FAULT"), 0);
  EXPECT_EQ(Logged(after, "telemetry lost"), 0);
}

}  // namespace
