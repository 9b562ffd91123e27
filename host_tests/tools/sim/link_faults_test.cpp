// The operator link's error classes in closed loop: the scripted station
// (hal/common/scripted_operator.hpp) plays every fault of
// host_tests/firmware/data/fw_link_faults_scenario.json into the
// controller's decoder through the firmware's own loop, and the telemetry
// shows each in its counter, in the cycle it happened, and the reactions:
// a degraded link and a timeout stop the machine, and only a good link and
// an acknowledgement at neutral release it. The boards run the same
// scenario bit-identically (host_tests/firmware/CMakeLists.txt).
#include <gtest/gtest.h>

#include <string>

#include "test_tables.hpp"
#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"

namespace {

using core::link::LinkCounters;
using core::link::LinkState;

const tools::sim::RunResult& FaultRun() {
  static const tools::sim::RunResult r = [] {
    static const auto tables =
        test_support::MakeTables(test_support::TestContents({}, test_support::CornerStencil(8.0, -1.8, 4.0)));
    tools::sim::Scenario s = tools::sim::LoadScenario(STICKSLIP_FW_DATA_SOURCE "/fw_link_faults_scenario.json");
    // The boards run it on their test machine; this one starts where the corner dig does.
    const tools::sim::Scenario corner = tools::sim::LoadScenario(STICKSLIP_SIM_TEST_DATA "/corner_test.json");
    for (int j = 0; j < 4; ++j) s.initial_joints_deg[j] = corner.initial_joints_deg[j];
    tools::sim::RunInputs in;
    in.image = tables.Bytes();
    in.script = tools::sim::CompileRunScript(s, test_support::kTestMachineId, 0, 1);
    in.scenario_name = s.name;
    in.period_s = s.period_s;
    return tools::sim::RunSimulation(in);
  }();
  return r;
}

// The first cycle of the phase called `name`.
std::uint32_t PhaseStart(const std::string& name) {
  for (const auto& p : FaultRun().trace.phases) {
    if (p.name == name) return static_cast<std::uint32_t>(p.first_cycle);
  }
  ADD_FAILURE() << "no phase " << name;
  return 0;
}

const core::TelemetryRecord& At(std::uint32_t cycle) { return FaultRun().trace.samples.at(cycle).telemetry; }

std::uint32_t Sum(const LinkCounters& c) {
  return c.corruption + c.repetition + c.loss + c.wrong_order + c.insertion + c.delay + c.masquerade + c.addressing;
}

struct OneFault {
  const char* phase;
  std::uint32_t LinkCounters::*counter;
};

TEST(LinkFaultsClosedLoop, EachFaultyFrameLandsInItsOwnCounterInItsCycleAndStopsNothing) {
  ASSERT_TRUE(FaultRun().tables_valid) << FaultRun().tables_error;
  const OneFault faults[] = {
      {"corrupt", &LinkCounters::corruption},
      {"repeat", &LinkCounters::repetition},
      {"masquerade", &LinkCounters::masquerade},
      {"misaddress", &LinkCounters::addressing},
      {"old sequence", &LinkCounters::wrong_order},
      {"insertion", &LinkCounters::insertion},
      {"delayed", &LinkCounters::delay},
  };
  for (const OneFault& f : faults) {
    const std::uint32_t c = PhaseStart(f.phase);
    const LinkCounters& before = At(c - 1).link.counters;
    const LinkCounters& now = At(c).link.counters;
    EXPECT_EQ(now.*f.counter, before.*f.counter + 1) << f.phase;
    EXPECT_EQ(Sum(now), Sum(before) + 1) << f.phase << ": counted in one class only";
    EXPECT_EQ(now.good, before.good) << f.phase;
    EXPECT_EQ(At(c).link.state, LinkState::kOk) << f.phase << ": one bad frame in 16 is not a degraded link";
    EXPECT_EQ(At(c).fault, core::FaultCode::kNone) << f.phase;
    EXPECT_EQ(At(c).link.last_good_age_us, 10000u) << f.phase << ": the last good frame is the last cycle's";
    EXPECT_EQ(At(c + 1).link.counters.good, now.good + 1) << f.phase << ": the next good frame is taken";
  }
  // The corrupted frame was a real one, damaged: the next good frame shows it lost.
  EXPECT_EQ(At(PhaseStart("good 1")).link.counters.loss, At(PhaseStart("corrupt")).link.counters.loss + 1);
}

TEST(LinkFaultsClosedLoop, AShortOutageCountsItsLostFramesAndStopsNothing) {
  const std::uint32_t lost = PhaseStart("lost for 100 ms");
  const std::uint32_t back = PhaseStart("good 8");
  EXPECT_EQ(At(back - 1).link.last_good_age_us, 100000u);
  EXPECT_EQ(At(back).link.counters.loss, At(lost - 1).link.counters.loss + (back - lost));
  for (std::uint32_t c = lost; c <= back; ++c) EXPECT_EQ(At(c).fault, core::FaultCode::kNone) << c;
}

TEST(LinkFaultsClosedLoop, ABurstOfFourBadFramesInSixteenDegradesTheLinkUntilAnAcknowledgementAtNeutral) {
  const std::uint32_t burst = PhaseStart("a burst of 4 corrupt frames");
  EXPECT_EQ(At(burst + 2).link.state, LinkState::kOk);  // 3 bad of 16: not yet
  EXPECT_EQ(At(burst + 2).fault, core::FaultCode::kNone);
  EXPECT_EQ(At(burst + 3).link.state, LinkState::kDegraded);
  EXPECT_EQ(At(burst + 3).fault, core::FaultCode::kLinkDegraded);
  EXPECT_EQ(At(burst + 3).status, core::CycleStatus::kSafeState);
  const std::uint32_t ack = PhaseStart("acknowledge at neutral");
  for (std::uint32_t c = burst + 3; c < ack; ++c) {
    EXPECT_EQ(At(c).fault, core::FaultCode::kLinkDegraded) << c << ": good frames alone release nothing";
  }
  EXPECT_EQ(At(ack - 1).link.state, LinkState::kOk);  // the bad frames have left the window
  EXPECT_EQ(At(ack).fault, core::FaultCode::kNone);
  EXPECT_EQ(At(PhaseStart("reach out again") + 1).status, core::CycleStatus::kRunning);
}

TEST(LinkFaultsClosedLoop, ALongOutageTimesOutWithinTheTimeoutPlusOneCycleAndTheLinkResynchronises) {
  const std::uint32_t lost = PhaseStart("lost for 500 ms: timed out, beyond the sequence window");
  const std::uint32_t last_good = lost - 1;
  std::uint32_t stopped = 0;
  for (std::uint32_t c = lost; c < lost + 50 && stopped == 0; ++c) {
    if (At(c).fault == core::FaultCode::kLinkTimeout) stopped = c;
  }
  ASSERT_NE(stopped, 0u);
  const std::uint64_t after_us = At(stopped).time_us - At(last_good).time_us;
  EXPECT_GE(after_us, 200000u);
  EXPECT_LE(after_us, 200000u + 10000u) << "the timeout plus one cycle";
  EXPECT_EQ(At(stopped).status, core::CycleStatus::kSafeState);
  EXPECT_EQ(At(stopped).link.state, LinkState::kTimedOut);
  // 50 frames were lost: more than the sequence window, yet the first frame
  // after the timeout is taken (and the 50 counted), and the machine stays
  // held until the acknowledgement at neutral.
  const std::uint32_t back = PhaseStart("frames again, held");
  EXPECT_EQ(At(back).link.state, LinkState::kOk);
  EXPECT_EQ(At(back).link.counters.insertion, At(lost - 1).link.counters.insertion);
  EXPECT_EQ(At(back).link.counters.loss, At(lost - 1).link.counters.loss + 50);
  EXPECT_EQ(At(back).fault, core::FaultCode::kLinkTimeout);
  const std::uint32_t ack = PhaseStart("acknowledge at neutral after the outage");
  EXPECT_EQ(At(ack).fault, core::FaultCode::kNone);
  EXPECT_EQ(At(PhaseStart("reach in") + 1).status, core::CycleStatus::kRunning);
}

TEST(LinkFaultsClosedLoop, EveryFrameSentWholeIsCountedGood) {
  const core::TelemetryRecord& last = FaultRun().trace.samples.back().telemetry;
  const std::uint32_t cycles = static_cast<std::uint32_t>(FaultRun().trace.samples.size());
  // One frame per cycle, less the 60 lost, the 7 faulty frames and the burst of 4.
  EXPECT_EQ(last.link.counters.good, cycles - 60 - 7 - 4);
  EXPECT_EQ(last.link.counters.corruption, 5u);
  EXPECT_EQ(last.link.counters.loss, 60u + 5u);  // the outages, and the 5 corrupted frames' numbers
  EXPECT_EQ(last.fault, core::FaultCode::kNone);
}

}  // namespace
