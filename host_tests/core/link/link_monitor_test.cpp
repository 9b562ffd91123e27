// The link monitor (core/link/link_monitor.hpp): each error class of
// IEC 61784-3 increments exactly its own counter, the loss count, the
// timeout within one cycle of its bound at any phase, and degradation.
#include "core/link/link_monitor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace {

using core::link::FrameEvent;
using core::link::LinkCounters;
using core::link::LinkMonitor;
using core::link::LinkState;

constexpr std::uint32_t kStation = 0x5EA7u;
constexpr std::uint32_t kMachine = 0x0BADF00Du;
constexpr std::uint64_t kPeriodUs = 10000;
// The station's clock runs far from the machine's: only differences count.
constexpr std::uint64_t kSenderEpochUs = 987654321000ull;

core::link::LinkConfig Config() { return core::link::LinkConfig{kStation, kMachine}; }

struct Frame {
  std::uint8_t bytes[core::link::kCommandFrameBytes];
};

Frame Make(std::uint32_t sequence, std::uint64_t sent_us, std::uint32_t source = kStation,
           std::uint32_t destination = kMachine) {
  core::link::CommandFrame f{};
  f.command = core::OperatorCommand{100, -200, 0, 5, false};
  f.sequence = sequence;
  f.source_id = source;
  f.destination_id = destination;
  f.timestamp_us = kSenderEpochUs + sent_us;
  Frame out{};
  core::link::EncodeCommandFrame(f, out.bytes);
  return out;
}

FrameEvent Send(LinkMonitor& m, const Frame& f, std::uint64_t now_us) {
  return m.Accept(f.bytes, sizeof(f.bytes), now_us).event;
}

// A monitor that has taken frames 1..3, each sent at k * period and received 1 ms later.
LinkMonitor Running() {
  LinkMonitor m(Config());
  for (std::uint32_t s = 1; s <= 3; ++s)
    EXPECT_EQ(Send(m, Make(s, s * kPeriodUs), s * kPeriodUs + 1000), FrameEvent::kGood);
  return m;
}

LinkCounters Good3() {
  LinkCounters c{};
  c.good = 3;
  return c;
}

constexpr std::uint64_t kNow = 4 * kPeriodUs + 1000;  // when frame 4 is due

TEST(LinkMonitor, GoodFramesCountAndCarryTheCommand) {
  LinkMonitor m = Running();
  EXPECT_EQ(m.counters(), Good3());
  const Frame f = Make(4, 4 * kPeriodUs);
  const auto r = m.Accept(f.bytes, sizeof(f.bytes), kNow);
  EXPECT_EQ(r.event, FrameEvent::kGood);
  EXPECT_EQ(r.frame.command.swing, -200);
  EXPECT_EQ(m.last_sequence(), 4u);
  EXPECT_EQ(m.Tick(kNow), LinkState::kOk);
}

TEST(LinkMonitor, Corruption) {
  LinkMonitor m = Running();
  Frame f = Make(4, 4 * kPeriodUs);
  f.bytes[20] ^= 0x01;
  const auto r = m.Accept(f.bytes, sizeof(f.bytes), kNow);
  EXPECT_EQ(r.event, FrameEvent::kCorruption);
  EXPECT_EQ(r.verdict, core::link::FrameVerdict::kBadCrc);
  EXPECT_EQ(r.frame, core::link::CommandFrame{});
  EXPECT_EQ(m.Accept(f.bytes, 39, kNow).event, FrameEvent::kCorruption);  // wrong size
  LinkCounters want = Good3();
  want.corruption = 2;
  EXPECT_EQ(m.counters(), want);
  EXPECT_EQ(m.last_sequence(), 3u);
}

TEST(LinkMonitor, Repetition) {
  LinkMonitor m = Running();
  EXPECT_EQ(Send(m, Make(3, 3 * kPeriodUs), kNow), FrameEvent::kRepetition);
  LinkCounters want = Good3();
  want.repetition = 1;
  EXPECT_EQ(m.counters(), want);
}

TEST(LinkMonitor, LossCountsTheMissingFrames) {
  LinkMonitor m = Running();
  EXPECT_EQ(Send(m, Make(8, 8 * kPeriodUs), 8 * kPeriodUs + 1000), FrameEvent::kGood);  // 4..7 lost
  LinkCounters want = Good3();
  want.good = 4;
  want.loss = 4;
  EXPECT_EQ(m.counters(), want);
  EXPECT_EQ(m.last_sequence(), 8u);
}

TEST(LinkMonitor, WrongOrder) {
  LinkMonitor m = Running();
  EXPECT_EQ(Send(m, Make(2, 2 * kPeriodUs), kNow), FrameEvent::kWrongOrder);
  EXPECT_EQ(Send(m, Make(3u + 0x80000000u, 4 * kPeriodUs), kNow), FrameEvent::kWrongOrder);  // half the circle away
  LinkCounters want = Good3();
  want.wrong_order = 2;
  EXPECT_EQ(m.counters(), want);
}

TEST(LinkMonitor, InsertionBeyondTheWindowOrAheadOfTheClock) {
  LinkMonitor m = Running();
  EXPECT_EQ(Send(m, Make(3 + core::link::kSequenceWindow + 1, 4 * kPeriodUs), kNow), FrameEvent::kInsertion);
  // Stamped 60 ms in the future of the learned sender clock.
  EXPECT_EQ(Send(m, Make(4, 4 * kPeriodUs + 61000), kNow), FrameEvent::kInsertion);
  LinkCounters want = Good3();
  want.insertion = 2;
  EXPECT_EQ(m.counters(), want);
  // The window's last sequence is still a (lossy) good frame.
  EXPECT_EQ(Send(m, Make(3 + core::link::kSequenceWindow, 4 * kPeriodUs), kNow), FrameEvent::kGood);
}

TEST(LinkMonitor, UnacceptableDelay) {
  LinkMonitor m = Running();
  // Sent at 40 ms, received 1 ms + max delay + 1 µs later than the fastest frame.
  const std::uint64_t late = 4 * kPeriodUs + 1000 + core::link::kDefaultMaxDelayUs + 1;
  EXPECT_EQ(Send(m, Make(4, 4 * kPeriodUs), late), FrameEvent::kDelay);
  LinkCounters want = Good3();
  want.delay = 1;
  EXPECT_EQ(m.counters(), want);
  // Exactly at the bound it is still good.
  EXPECT_EQ(Send(m, Make(4, 4 * kPeriodUs), late - 1), FrameEvent::kGood);
}

TEST(LinkMonitor, AFasterFrameTightensTheClockOffset) {
  LinkMonitor m(Config());
  EXPECT_EQ(Send(m, Make(1, 0), 30000), FrameEvent::kGood);                     // the first frame took 30 ms
  EXPECT_EQ(Send(m, Make(2, kPeriodUs), kPeriodUs + 1000), FrameEvent::kGood);  // this one 1 ms: early by 29 ms
  // Now 1 ms is the baseline: 1 ms + 50 ms + 1 µs is late.
  EXPECT_EQ(Send(m, Make(3, 2 * kPeriodUs), 2 * kPeriodUs + 51001), FrameEvent::kDelay);
}

TEST(LinkMonitor, Masquerade) {
  LinkMonitor m = Running();
  EXPECT_EQ(Send(m, Make(4, 4 * kPeriodUs, kStation + 1), kNow), FrameEvent::kMasquerade);
  LinkCounters want = Good3();
  want.masquerade = 1;
  EXPECT_EQ(m.counters(), want);
}

TEST(LinkMonitor, WrongAddressing) {
  LinkMonitor m = Running();
  EXPECT_EQ(Send(m, Make(4, 4 * kPeriodUs, kStation, kMachine ^ 1u), kNow), FrameEvent::kAddressing);
  LinkCounters want = Good3();
  want.addressing = 1;
  EXPECT_EQ(m.counters(), want);
}

TEST(LinkMonitor, AMasqueradingFirstFrameTeachesNothing) {
  LinkMonitor m(Config());
  EXPECT_EQ(Send(m, Make(100, 0, kStation + 1), 1000), FrameEvent::kMasquerade);
  EXPECT_FALSE(m.has_good_frame());
  EXPECT_EQ(m.Tick(1000), LinkState::kTimedOut);
  EXPECT_EQ(core::link::LastGoodAgeUs(m, 1000), 0xFFFFFFFFu);
}

TEST(LinkMonitor, SequenceWrapsAroundTwoToThe32) {
  LinkMonitor m(Config());
  EXPECT_EQ(Send(m, Make(0xFFFFFFFFu, 0), 1000), FrameEvent::kGood);
  EXPECT_EQ(Send(m, Make(0, kPeriodUs), kPeriodUs + 1000), FrameEvent::kGood);
  EXPECT_EQ(m.counters().loss, 0u);
}

// Tick every cycle from a random phase; the last good frame arrives at a
// random time. The verdict turns within [timeout, timeout + one cycle].
TEST(LinkMonitor, TimesOutWithinTimeoutPlusOneCycleAtAnyPhase) {
  std::mt19937_64 rng(61784);
  std::uint64_t worst_us = 0;
  std::uint64_t best_us = ~std::uint64_t{0};
  for (int trial = 0; trial < 1000; ++trial) {
    LinkMonitor m(Config());
    const std::uint64_t phase_us = rng() % kPeriodUs;
    const std::uint64_t last_good_us = 1000000 + rng() % 100000;
    EXPECT_EQ(Send(m, Make(1, last_good_us), last_good_us + 500), FrameEvent::kGood);
    std::uint64_t t = 1000000 + phase_us;
    while (t < last_good_us + 500) t += kPeriodUs;
    while (m.Tick(t) != LinkState::kTimedOut) {
      t += kPeriodUs;
      ASSERT_LT(t, last_good_us + 10 * core::link::kDefaultTimeoutUs);
    }
    const std::uint64_t after_us = t - (last_good_us + 500);
    worst_us = std::max(worst_us, after_us);
    best_us = std::min(best_us, after_us);
  }
  EXPECT_LE(worst_us, core::link::kDefaultTimeoutUs + kPeriodUs);
  EXPECT_GE(best_us, core::link::kDefaultTimeoutUs);
  EXPECT_GT(worst_us, core::link::kDefaultTimeoutUs);  // the phases did vary
}

TEST(LinkMonitor, TimeoutIsConfigurableAndAgeSaturates) {
  core::link::LinkConfig c = Config();
  c.timeout_us = 30000;
  LinkMonitor m(c);
  EXPECT_EQ(Send(m, Make(1, 0), 1000), FrameEvent::kGood);
  EXPECT_EQ(m.Tick(30999), LinkState::kOk);
  EXPECT_EQ(core::link::LastGoodAgeUs(m, 30999), 29999u);
  EXPECT_EQ(m.Tick(31000), LinkState::kTimedOut);
  EXPECT_EQ(core::link::LastGoodAgeUs(m, 500), 0u);  // a clock read before the frame
  EXPECT_EQ(core::link::LastGoodAgeUs(m, 1ull << 40), 0xFFFFFFFFu);
}

TEST(LinkMonitor, DegradedAboveThreeBadInTheLastSixteen) {
  LinkMonitor m = Running();
  Frame bad = Make(99, 0);
  bad.bytes[0] ^= 0xFF;
  std::uint32_t seq = 4;
  std::uint64_t now = kNow;
  auto good = [&] {
    EXPECT_EQ(Send(m, Make(seq, seq * kPeriodUs), now), FrameEvent::kGood);
    ++seq;
    now += kPeriodUs;
  };
  for (std::uint32_t i = 0; i < core::link::kDegradedBadFrames; ++i) {
    Send(m, bad, now);
    good();
  }
  EXPECT_EQ(m.Tick(now), LinkState::kOk);  // 3 of 16: tolerated
  Send(m, bad, now);
  EXPECT_TRUE(core::link::LinkDegraded(m));
  EXPECT_EQ(m.Tick(now), LinkState::kDegraded);
  // Once the first bad frame falls out of the window, it recovers.
  for (int i = 0; i < 9; ++i) good();
  EXPECT_EQ(m.Tick(now), LinkState::kDegraded);
  good();
  EXPECT_EQ(m.Tick(now), LinkState::kOk);
  // Timed out wins over degraded.
  for (int i = 0; i < 4; ++i) Send(m, bad, now);
  EXPECT_EQ(m.Tick(now + core::link::kDefaultTimeoutUs), LinkState::kTimedOut);
}

TEST(LinkMonitor, AfterATimeoutTheNextGoodFrameResynchronisesAndCountsTheGap) {
  LinkMonitor m = Running();  // frames 1..3, the last received at 31 ms
  const std::uint64_t later = 3 * kPeriodUs + 1000 + core::link::kDefaultTimeoutUs;
  // Before the timeout a frame 100 ahead is an insertion...
  EXPECT_EQ(Send(m, Make(103, later - 2000), later - 1000), FrameEvent::kInsertion);
  // ...after it, the station that sent on through the outage is heard again,
  // and the 99 frames between count as lost.
  EXPECT_EQ(m.Tick(later), LinkState::kTimedOut);
  EXPECT_EQ(Send(m, Make(103, later), later), FrameEvent::kGood);
  EXPECT_EQ(m.counters().loss, 99u);
  EXPECT_EQ(m.last_sequence(), 103u);
  EXPECT_EQ(m.Tick(later), LinkState::kOk);
  // The rules apply again from there: a repeat is a repetition.
  EXPECT_EQ(Send(m, Make(103, later), later + 100), FrameEvent::kRepetition);
}

TEST(LinkMonitor, AStationThatRestartedIsHeardAfterTheTimeout) {
  LinkMonitor m = Running();
  const std::uint64_t later = 3 * kPeriodUs + 1000 + core::link::kDefaultTimeoutUs;
  // Its sequence back at 1 and a new clock: wrong order while the link lives,
  // taken once it has timed out, and no loss invented.
  EXPECT_EQ(Send(m, Make(1, 5), later - 1000), FrameEvent::kWrongOrder);
  EXPECT_EQ(Send(m, Make(1, 5), later), FrameEvent::kGood);
  EXPECT_EQ(m.counters().loss, 0u);
  EXPECT_EQ(Send(m, Make(2, 5 + kPeriodUs), later + kPeriodUs), FrameEvent::kGood);
  // Its new clock was learned: a frame stamped on time is not late.
  EXPECT_EQ(m.counters().delay, 0u);
}

TEST(LinkMonitor, AResynchronisingFrameMustStillComeFromTheStationToThisMachine) {
  LinkMonitor m = Running();
  const std::uint64_t later = 3 * kPeriodUs + 1000 + core::link::kDefaultTimeoutUs;
  EXPECT_EQ(Send(m, Make(50, later, kStation ^ 1u), later), FrameEvent::kMasquerade);
  EXPECT_EQ(Send(m, Make(50, later, kStation, kMachine ^ 1u), later), FrameEvent::kAddressing);
  Frame corrupt = Make(50, later);
  corrupt.bytes[10] ^= 0x01;
  EXPECT_EQ(Send(m, corrupt, later), FrameEvent::kCorruption);
  EXPECT_EQ(m.Tick(later), LinkState::kTimedOut);
}

}  // namespace
