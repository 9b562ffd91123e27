#include "tools/sim/simulated_station.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "tools/common/tool_error.hpp"
#include "tools/sim/scenario.hpp"

namespace tools::sim {
namespace {

constexpr std::uint32_t kMachineId = 0x1234ABCDu;
constexpr std::uint32_t kPeriodUs = 10000;

// Two seconds of distinct commands, 10 ms cycles.
CompiledScript TestScript(double seconds = 2.0) {
  Scenario s;
  s.name = "station";
  s.period_s = kPeriodUs * 1e-6;
  s.phases.push_back({"out", seconds / 2, 0.5, 0, -0.3, 0});
  s.phases.push_back({"in", seconds / 2, -0.7, 0.2, 0, 0.1});
  return CompileRunScript(s, kMachineId, 0);
}

struct Received {
  std::uint32_t cycle;
  core::link::CommandFrame frame;
};

// Runs `cycles` controller cycles' receive calls (every frame available,
// as the firmware's loop would take up to four) and decodes what came.
std::vector<Received> ReceiveAll(SimulatedStation& station, std::uint32_t cycles) {
  std::vector<Received> out;
  for (std::uint32_t c = 0; c < cycles; ++c) {
    for (;;) {
      std::uint8_t buffer[core::link::kReceiveBufferBytes];
      std::size_t size = 0;
      if (station.Receive(c, std::uint64_t{c} * kPeriodUs, buffer, size) != core::Status::kOk) break;
      Received r{c, {}};
      EXPECT_EQ(core::link::DecodeCommandFrame(buffer, size, r.frame), core::link::FrameVerdict::kOk);
      out.push_back(r);
    }
  }
  return out;
}

// The first cycle whose time is at or after `arrival_us`.
std::uint32_t FirstCycleAtOrAfter(std::int64_t arrival_us) {
  if (arrival_us <= 0) return 0;
  return static_cast<std::uint32_t>((arrival_us + kPeriodUs - 1) / kPeriodUs);
}

TEST(SimulatedStation, SendsTheScriptAtItsOwnRateAndPhase) {
  const CompiledScript script = TestScript();
  hal::RunScript loaded;
  ASSERT_EQ(loaded.Load(script.bytes.data(), script.bytes.size()), core::Status::kOk);
  StationLinkModel link;
  link.phase_us = 7000;
  link.latency_us = 3000;
  SimulatedStation station(script.bytes, kMachineId, link, {});
  const std::vector<Received> got = ReceiveAll(station, 200);
  ASSERT_EQ(got.size(), station.deliveries().size());
  // 2 s at 50 Hz, plus the frame that was on its way when the machine started.
  ASSERT_EQ(got.size(), 101u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    const StationDelivery& d = station.deliveries()[i];
    const core::link::CommandFrame& f = got[i].frame;
    EXPECT_EQ(d.sent_us, 7000 + 20000 * (static_cast<std::int64_t>(i) - 1));
    EXPECT_EQ(d.arrival_us, d.sent_us + 3000);
    EXPECT_EQ(got[i].cycle, FirstCycleAtOrAfter(d.arrival_us)) << "frame " << i;
    EXPECT_EQ(f.sequence, i + 1);
    EXPECT_EQ(f.source_id, loaded.settings().link.station_id);
    EXPECT_EQ(f.destination_id, kMachineId);
    EXPECT_EQ(static_cast<std::int64_t>(f.timestamp_us), d.sent_us + 1000000000);
    hal::ScriptedCommand want{};
    const std::int64_t t = d.sent_us < 0 ? 0 : d.sent_us;
    ASSERT_TRUE(loaded.CommandAt(static_cast<std::uint32_t>(t / kPeriodUs), want));
    EXPECT_EQ(f.command, want.command) << "frame " << i;
  }
  EXPECT_NE(got.front().frame.command, got.back().frame.command);  // both phases were sent
  EXPECT_EQ(got.front().cycle, 0u);                                // a frame is there at the first cycle
}

TEST(SimulatedStation, SeveralFramesMayArriveInOneCycleInOrder) {
  StationLinkModel link;
  link.send_interval_us = 2500;  // four per cycle
  link.latency_us = 0;
  SimulatedStation station(TestScript().bytes, kMachineId, link, {});
  const std::vector<Received> got = ReceiveAll(station, 20);
  std::vector<int> per_cycle(20, 0);
  for (std::size_t i = 0; i < got.size(); ++i) {
    ++per_cycle[got[i].cycle];
    if (i > 0) {
      EXPECT_EQ(got[i].frame.sequence, got[i - 1].frame.sequence + 1);
    }
  }
  for (std::uint32_t c = 1; c < 20; ++c) EXPECT_EQ(per_cycle[c], 4) << "cycle " << c;
}

TEST(SimulatedStation, JitterDelaysEachFrameWithinItsBoundAndDeliversInArrivalOrder) {
  StationLinkModel link;
  link.latency_us = 4000;
  link.jitter_us = 30000;  // more than the send interval: frames overtake each other
  link.seed = 9;
  SimulatedStation station(TestScript().bytes, kMachineId, link, {});
  const std::vector<Received> got = ReceiveAll(station, 220);
  ASSERT_GT(got.size(), 90u);
  bool overtaken = false, some_jitter = false;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const StationDelivery& d = station.deliveries()[i];
    EXPECT_GE(d.arrival_us - d.sent_us, 4000);
    EXPECT_LE(d.arrival_us - d.sent_us, 34000);
    some_jitter = some_jitter || d.arrival_us - d.sent_us > 5000;
    EXPECT_EQ(got[i].cycle, FirstCycleAtOrAfter(d.arrival_us));
    if (i > 0) {
      EXPECT_GE(d.arrival_us, station.deliveries()[i - 1].arrival_us);
      overtaken = overtaken || d.sequence < station.deliveries()[i - 1].sequence;
    }
  }
  EXPECT_TRUE(overtaken);
  EXPECT_TRUE(some_jitter);
}

// Lost frames of 10,000, for a fixed seed.
std::uint32_t LostOf(double rate, std::uint64_t seed) {
  StationLinkModel link;
  link.send_interval_us = 1000;
  link.loss_rate = rate;
  link.seed = seed;
  SimulatedStation station(TestScript(10.0).bytes, kMachineId, link, {});
  ReceiveAll(station, 1000);  // 10 s: 10,000 frames sent in the machine's time, and the lead
  const StationStats& s = station.stats();
  // Every frame sent is lost or delivered, but for the few still on their way.
  EXPECT_LE(s.frames_lost + s.frames_delivered, s.frames_sent);
  EXPECT_LE(s.frames_sent - s.frames_lost - s.frames_delivered, 6u);
  return s.frames_lost;
}

TEST(SimulatedStation, LossRatesStayWithinFourSigmaForAFixedSeed) {
  for (const double p : {0.01, 0.1, 0.3}) {
    const double n = 10000, sigma = std::sqrt(n * p * (1 - p));
    const double lost = LostOf(p, 42);
    EXPECT_NEAR(lost, n * p, 4 * sigma) << "rate " << p;
  }
  EXPECT_EQ(LostOf(0, 42), 0u);
  EXPECT_GT(LostOf(1, 42), 9990u);
  EXPECT_EQ(LostOf(0.1, 42), LostOf(0.1, 42));  // deterministic
  EXPECT_NE(LostOf(0.1, 42), LostOf(0.1, 43));
}

TEST(SimulatedStation, NothingSentFromTheOutageOnGetsThrough) {
  StationLinkModel link;
  link.latency_us = 15000;
  link.outage_from_us = 500000;
  SimulatedStation station(TestScript().bytes, kMachineId, link, {});
  ReceiveAll(station, 200);
  const std::vector<StationDelivery>& d = station.deliveries();
  ASSERT_FALSE(d.empty());
  for (const StationDelivery& x : d) EXPECT_LT(x.sent_us, 500000);
  // The last frame sent before the outage still arrives, after it.
  EXPECT_EQ(d.back().sent_us, 480000);
  EXPECT_EQ(d.back().cycle, 50u);
  EXPECT_EQ(station.stats().frames_cut, station.stats().frames_sent - d.size());
  EXPECT_EQ(station.stats().frames_cut, 75u);  // 0.5 s .. 2 s at 50 Hz
}

core::link::ReturnFrame SafeState(core::FaultCode fault, std::uint32_t last_sequence) {
  core::link::ReturnFrame r{};
  r.machine_id = kMachineId;
  r.status = core::CycleStatus::kSafeState;
  r.fault = fault;
  r.last_sequence = last_sequence;
  return r;
}

void SendReturn(SimulatedStation& station, std::uint32_t cycle, const core::link::ReturnFrame& r) {
  std::uint8_t bytes[core::link::kReturnFrameBytes];
  core::link::EncodeReturnFrame(r, bytes);
  ASSERT_EQ(station.Send(cycle, bytes), core::Status::kOk);
}

TEST(SimulatedStation, AnOperatorAcknowledgesALinkFaultAtNeutralThenResumes) {
  StationLinkModel link;
  link.latency_us = 2000;
  StationOperator op;
  op.recover = true;
  op.ack_frames = 3;
  SimulatedStation station(TestScript().bytes, kMachineId, link, op);
  std::vector<Received> got = ReceiveAll(station, 10);
  // The machine reports a timeout at cycle 9 (arriving at 92 ms), and a sensor fault, which is not the link's.
  SendReturn(station, 9, SafeState(core::FaultCode::kLinkTimeout, got.back().frame.sequence));
  SendReturn(station, 9, SafeState(core::FaultCode::kSensorFault, got.back().frame.sequence));
  std::vector<Received> later;
  for (std::uint32_t c = 10; c < 30; ++c) {
    std::uint8_t buffer[core::link::kReceiveBufferBytes];
    std::size_t size = 0;
    while (station.Receive(c, std::uint64_t{c} * kPeriodUs, buffer, size) == core::Status::kOk) {
      Received r{c, {}};
      ASSERT_EQ(core::link::DecodeCommandFrame(buffer, size, r.frame), core::link::FrameVerdict::kOk);
      later.push_back(r);
    }
    // A stale report (its last sequence not past the acknowledgement) starts no second recovery.
    if (c == 15) SendReturn(station, c, SafeState(core::FaultCode::kLinkTimeout, later.back().frame.sequence));
  }
  ASSERT_GE(later.size(), 6u);
  // Frames sent at 100, 120, 140 ms acknowledge at neutral; 160 ms resumes the script.
  int acks = 0;
  for (const Received& r : later) {
    const core::OperatorCommand& c = r.frame.command;
    if (c.acknowledge) {
      ++acks;
      EXPECT_EQ(c.reach, 0);
      EXPECT_EQ(c.lift, 0);
    }
  }
  EXPECT_EQ(acks, 3);
  EXPECT_TRUE(later[0].frame.command.acknowledge);
  EXPECT_FALSE(later[3].frame.command.acknowledge);
  EXPECT_EQ(later[3].frame.command.reach, got.back().frame.command.reach);
  EXPECT_EQ(station.stats().recoveries, 1u);
  EXPECT_EQ(station.stats().paused_us, 60000u);
  // A report past the acknowledgement that still shows the fault starts another.
  SendReturn(station, 30, SafeState(core::FaultCode::kLinkDegraded, later.back().frame.sequence + 5));
  std::uint8_t buffer[core::link::kReceiveBufferBytes];
  std::size_t size = 0;
  for (std::uint32_t c = 30; c < 40; ++c) {
    while (station.Receive(c, std::uint64_t{c} * kPeriodUs, buffer, size) == core::Status::kOk) {
    }
  }
  EXPECT_EQ(station.stats().recoveries, 2u);
}

TEST(SimulatedStation, WithoutTheOperatorsRecoveryTheScriptPlaysOn) {
  SimulatedStation station(TestScript().bytes, kMachineId, {}, {});
  ReceiveAll(station, 5);
  SendReturn(station, 4, SafeState(core::FaultCode::kLinkTimeout, 3));
  std::uint8_t buffer[core::link::kReceiveBufferBytes];
  std::size_t size = 0;
  for (std::uint32_t c = 5; c < 30; ++c) {
    while (station.Receive(c, std::uint64_t{c} * kPeriodUs, buffer, size) == core::Status::kOk) {
      core::link::CommandFrame f{};
      ASSERT_EQ(core::link::DecodeCommandFrame(buffer, size, f), core::link::FrameVerdict::kOk);
      EXPECT_FALSE(f.command.acknowledge);
    }
  }
  EXPECT_EQ(station.stats().recoveries, 0u);
}

TEST(SimulatedStation, RefusesAModelOutOfRange) {
  const CompiledScript script = TestScript();
  StationLinkModel bad;
  bad.phase_us = bad.send_interval_us;
  EXPECT_THROW(SimulatedStation(script.bytes, kMachineId, bad, {}), ToolError);
  bad = {};
  bad.loss_rate = 1.5;
  EXPECT_THROW(SimulatedStation(script.bytes, kMachineId, bad, {}), ToolError);
  bad = {};
  bad.send_interval_us = 10;
  EXPECT_THROW(SimulatedStation(script.bytes, kMachineId, bad, {}), ToolError);
  bad = {};
  bad.clock_offset_us = 0;
  EXPECT_THROW(SimulatedStation(script.bytes, kMachineId, bad, {}), ToolError);
  StationOperator op;
  op.ack_frames = 0;
  EXPECT_THROW(SimulatedStation(script.bytes, kMachineId, {}, op), ToolError);
  std::vector<std::uint8_t> cut(script.bytes.begin(), script.bytes.begin() + 20);
  EXPECT_THROW(SimulatedStation(cut, kMachineId, {}, {}), ToolError);
}

TEST(SimulatedStation, StopsOnceTheScriptIsSentAndTheLingerPassed) {
  SimulatedStation station(TestScript(0.2).bytes, kMachineId, {}, {});
  station.set_linger_us(100000);
  ReceiveAll(station, 25);
  EXPECT_EQ(*station.finished(), 0);
  EXPECT_EQ(station.stats().script_end_us, 200000u);
  std::uint8_t buffer[core::link::kReceiveBufferBytes];
  std::size_t size = 0;
  static_cast<void>(station.Receive(31, 310000, buffer, size));
  EXPECT_NE(*station.finished(), 0);
}

}  // namespace
}  // namespace tools::sim
