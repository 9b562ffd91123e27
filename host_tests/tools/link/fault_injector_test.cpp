// The proxy's faults without sockets: each rewrite gives the frame the
// controller's monitor must put in the fault's class, the seeded decisions
// repeat, and the extreme rates do what they say.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "core/link/link_frame.hpp"
#include "core/link/link_monitor.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/link/fault_injector.hpp"

namespace {

using core::link::CommandFrame;
using core::link::FrameVerdict;
using tools::link::FaultInjector;
using tools::link::InjectorConfig;
using tools::link::Outgoing;

constexpr std::uint32_t kStation = 0x53544E31u;
constexpr std::uint32_t kMachine = 0x1234ABCDu;

std::vector<std::uint8_t> Frame(std::uint32_t sequence) {
  const CommandFrame f{{100, -200, -500, 7, sequence % 2 == 0}, sequence, kStation, kMachine, 1000u * sequence};
  std::uint8_t bytes[core::link::kCommandFrameBytes];
  core::link::EncodeCommandFrame(f, bytes);
  return {bytes, bytes + sizeof bytes};
}

CommandFrame Decode(const std::vector<std::uint8_t>& bytes, FrameVerdict expected = FrameVerdict::kOk) {
  CommandFrame f{};
  EXPECT_EQ(core::link::DecodeCommandFrame(bytes.data(), bytes.size(), f), expected);
  return f;
}

// Every frame 1..count through the injector, in order.
std::vector<Outgoing> RunFrames(FaultInjector& injector, std::uint32_t count) {
  std::vector<Outgoing> out;
  for (std::uint32_t s = 1; s <= count; ++s) {
    const std::vector<std::uint8_t> f = Frame(s);
    for (Outgoing& o : injector.OnCommand(f.data(), f.size())) out.push_back(std::move(o));
  }
  for (Outgoing& o : injector.Flush()) out.push_back(std::move(o));
  return out;
}

InjectorConfig Only(double tools::link::FaultRates::*rate, double value = 1.0) {
  InjectorConfig c;
  c.rates.*rate = value;
  c.seed = 42;
  return c;
}

TEST(FrameRewrite, MasqueradeAndMisaddressDecodeWithOnlyTheIdChanged) {
  const std::vector<std::uint8_t> original = Frame(5);
  std::vector<std::uint8_t> m = original;
  tools::link::RewriteSourceId(m.data(), 0xDEADBEEFu);
  CommandFrame expected = Decode(original);
  expected.source_id = 0xDEADBEEFu;
  EXPECT_EQ(Decode(m), expected);
  core::link::LinkMonitor monitor({kStation, kMachine});
  EXPECT_EQ(monitor.Accept(m.data(), m.size(), 0).event, core::link::FrameEvent::kMasquerade);

  std::vector<std::uint8_t> a = original;
  tools::link::RewriteDestinationId(a.data(), 0x0BADF00Du);
  expected = Decode(original);
  expected.destination_id = 0x0BADF00Du;
  EXPECT_EQ(Decode(a), expected);
  EXPECT_EQ(monitor.Accept(a.data(), a.size(), 0).event, core::link::FrameEvent::kAddressing);
}

TEST(FrameRewrite, EveryOneToThreeBitFlipIsRefused) {
  const std::vector<std::uint8_t> original = Frame(9);
  for (std::uint32_t bit = 0; bit < 320; ++bit) {
    std::vector<std::uint8_t> f = original;
    tools::link::FlipBits(f.data(), &bit, 1);
    CommandFrame out{};
    EXPECT_NE(core::link::DecodeCommandFrame(f.data(), f.size(), out), FrameVerdict::kOk) << "bit " << bit;
  }
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::uint32_t a = static_cast<std::uint32_t>(rng() % 320);
    const std::uint32_t b = (a + 1 + static_cast<std::uint32_t>(rng() % 318)) % 320;
    std::uint32_t c = (b + 1) % 320;
    if (c == a) c = (c + 1) % 320;
    const std::uint32_t bits[3] = {a, b, c};
    std::vector<std::uint8_t> f = original;
    tools::link::FlipBits(f.data(), bits, 2 + trial % 2);
    CommandFrame out{};
    EXPECT_NE(core::link::DecodeCommandFrame(f.data(), f.size(), out), FrameVerdict::kOk) << a << " " << b << " " << c;
  }
}

TEST(FaultInjector, RateZeroForwardsEverythingUnchangedAndInOrder) {
  FaultInjector injector(InjectorConfig{});
  const std::vector<Outgoing> out = RunFrames(injector, 300);
  ASSERT_EQ(out.size(), 300u);
  for (std::uint32_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].bytes, Frame(i + 1));
    EXPECT_EQ(out[i].delay_ms, 0u);
  }
  const auto& c = injector.counts();
  EXPECT_EQ(c.frames_in, 300u);
  EXPECT_EQ(c.frames_out, 300u);
  EXPECT_EQ(c.dropped + c.corrupted + c.masqueraded + c.misaddressed + c.duplicated + c.reordered + c.delayed, 0u);
}

TEST(FaultInjector, RateOneDropsEverything) {
  FaultInjector injector(Only(&tools::link::FaultRates::drop));
  EXPECT_TRUE(RunFrames(injector, 100).empty());
  EXPECT_EQ(injector.counts().dropped, 100u);
  EXPECT_EQ(injector.counts().frames_out, 0u);
}

TEST(FaultInjector, RateOneCorruptsEveryFrameDetectably) {
  FaultInjector injector(Only(&tools::link::FaultRates::corrupt));
  const std::vector<Outgoing> out = RunFrames(injector, 200);
  ASSERT_EQ(out.size(), 200u);
  core::link::LinkMonitor monitor({kStation, kMachine});
  for (std::uint32_t i = 0; i < out.size(); ++i) {
    EXPECT_NE(out[i].bytes, Frame(i + 1));
    EXPECT_EQ(monitor.Accept(out[i].bytes.data(), out[i].bytes.size(), i).event, core::link::FrameEvent::kCorruption);
  }
  EXPECT_EQ(monitor.counters().corruption, 200u);
  EXPECT_EQ(injector.counts().corrupted, 200u);
}

TEST(FaultInjector, RateOneMasqueradeAndMisaddressChangeOnlyTheirId) {
  FaultInjector masquerade(Only(&tools::link::FaultRates::masquerade));
  FaultInjector misaddress(Only(&tools::link::FaultRates::misaddress));
  const std::vector<Outgoing> m = RunFrames(masquerade, 50);
  const std::vector<Outgoing> a = RunFrames(misaddress, 50);
  ASSERT_EQ(m.size(), 50u);
  ASSERT_EQ(a.size(), 50u);
  for (std::uint32_t i = 0; i < 50; ++i) {
    const CommandFrame original = Decode(Frame(i + 1));
    CommandFrame fm = Decode(m[i].bytes), fa = Decode(a[i].bytes);
    EXPECT_NE(fm.source_id, kStation);
    EXPECT_NE(fa.destination_id, kMachine);
    fm.source_id = kStation;
    fa.destination_id = kMachine;
    EXPECT_EQ(fm, original);
    EXPECT_EQ(fa, original);
  }
  EXPECT_EQ(masquerade.counts().masqueraded, 50u);
  EXPECT_EQ(misaddress.counts().misaddressed, 50u);
}

TEST(FaultInjector, OneContentFaultPerFrameAndNoCopiesOfFaultyFrames) {
  InjectorConfig c;
  c.rates.corrupt = c.rates.masquerade = c.rates.misaddress = c.rates.duplicate = 1.0;
  FaultInjector injector(c);
  EXPECT_EQ(RunFrames(injector, 40).size(), 40u);
  EXPECT_EQ(injector.counts().corrupted, 40u);
  EXPECT_EQ(injector.counts().masqueraded + injector.counts().misaddressed + injector.counts().duplicated, 0u);
}

TEST(FaultInjector, DuplicateReorderAndDelay) {
  FaultInjector duplicate(Only(&tools::link::FaultRates::duplicate));
  const std::vector<Outgoing> d = RunFrames(duplicate, 10);
  ASSERT_EQ(d.size(), 20u);
  for (std::uint32_t i = 0; i < 20; ++i) EXPECT_EQ(d[i].bytes, Frame(i / 2 + 1));
  EXPECT_EQ(duplicate.counts().duplicated, 10u);

  // Held back, sent after the next: 2 1 4 3 6 5 7 (the last one held is flushed at exit).
  FaultInjector reorder(Only(&tools::link::FaultRates::reorder));
  const std::vector<Outgoing> r = RunFrames(reorder, 7);
  const std::uint32_t order[] = {2, 1, 4, 3, 6, 5, 7};
  ASSERT_EQ(r.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(r[i].bytes, Frame(order[i])) << i;
  EXPECT_EQ(reorder.counts().reordered, 4u);
  EXPECT_EQ(reorder.counts().frames_out, 7u);

  InjectorConfig dc = Only(&tools::link::FaultRates::delay);
  dc.delay_ms = 250;
  FaultInjector delay(dc);
  for (const Outgoing& o : RunFrames(delay, 10)) EXPECT_EQ(o.delay_ms, 250u);
  EXPECT_EQ(delay.counts().delayed, 10u);
}

TEST(FaultInjector, InvalidDatagramsPassUnchanged) {
  InjectorConfig c;
  c.rates.masquerade = 1.0;
  FaultInjector injector(c);
  std::vector<std::uint8_t> bad_crc = Frame(3);
  bad_crc[37] ^= 0x10;
  const std::vector<std::uint8_t> short_one(10, 0xAB);
  const std::vector<Outgoing> a = injector.OnCommand(bad_crc.data(), bad_crc.size());
  const std::vector<Outgoing> b = injector.OnCommand(short_one.data(), short_one.size());
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].bytes, bad_crc);
  EXPECT_EQ(b[0].bytes, short_one);
  EXPECT_EQ(injector.counts().passed_invalid, 2u);
  EXPECT_EQ(injector.counts().masqueraded, 0u);
}

TEST(FaultInjector, TheSameSeedAndInputGiveTheSameOutput) {
  InjectorConfig c;
  c.rates = {0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2};
  c.seed = 1234;
  FaultInjector first(c), second(c);
  const std::vector<Outgoing> a = RunFrames(first, 500), b = RunFrames(second, 500);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].bytes, b[i].bytes) << i;
    EXPECT_EQ(a[i].delay_ms, b[i].delay_ms) << i;
  }
  EXPECT_EQ(first.counts().corrupted, second.counts().corrupted);
  EXPECT_GT(first.counts().dropped, 0u);
  EXPECT_GT(first.counts().delayed, 0u);

  c.seed = 1235;
  FaultInjector other(c);
  const std::vector<Outgoing> o = RunFrames(other, 500);
  bool differs = o.size() != a.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = o[i].bytes != a[i].bytes;
  EXPECT_TRUE(differs);
}

TEST(FaultInjector, RatesOutsideZeroToOneAreRefusedByName) {
  tools::link::FaultRates r;
  r.reorder = 1.5;
  try {
    tools::link::ValidateRates(r);
    ADD_FAILURE() << "1.5 accepted";
  } catch (const tools::ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("--reorder"), std::string::npos) << e.what();
  }
  r.reorder = 0;
  r.drop = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(tools::link::ValidateRates(r), tools::ToolError);
  r.drop = -0.01;
  EXPECT_THROW(tools::link::ValidateRates(r), tools::ToolError);
}

}  // namespace
