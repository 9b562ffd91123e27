// COBS framing (core/link/cobs.hpp): round trips of random payloads with
// zeros, the 254-byte block boundary, resynchronisation after garbage, and
// truncated and oversize frames counted and never overrun, and command
// frames carried through a noisy stream.
#include "core/link/cobs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "core/link/link_frame.hpp"

namespace {

using core::link::CobsDeframer;
using core::link::DeframeEvent;

std::vector<std::uint8_t> Encode(const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out(core::link::CobsEncodedBytes(payload.size()) + 1);
  const std::size_t n = core::link::CobsEncode(payload.data(), payload.size(), out.data(), out.size());
  // The bound is reached only by runs of 254 non-zero bytes; zeros cost nothing extra.
  EXPECT_GE(n, payload.size() + 2);
  EXPECT_LE(n, out.size());
  out.resize(n);
  return out;
}

// Every payload the deframer completes, in order.
std::vector<std::vector<std::uint8_t>> Feed(CobsDeframer& d, const std::vector<std::uint8_t>& stream) {
  std::vector<std::vector<std::uint8_t>> frames;
  for (const std::uint8_t b : stream) {
    if (d.Push(b) == DeframeEvent::kFrame) frames.emplace_back(d.payload(), d.payload() + d.payload_size());
  }
  return frames;
}

TEST(Cobs, KnownEncodings) {
  EXPECT_EQ(Encode({}), (std::vector<std::uint8_t>{0x01, 0x00}));
  EXPECT_EQ(Encode({0x00}), (std::vector<std::uint8_t>{0x01, 0x01, 0x00}));
  EXPECT_EQ(Encode({0x11, 0x22, 0x00, 0x33}), (std::vector<std::uint8_t>{0x03, 0x11, 0x22, 0x02, 0x33, 0x00}));
  std::vector<std::uint8_t> full(254, 0x42);
  const auto e = Encode(full);
  ASSERT_EQ(e.size(), 257u);
  EXPECT_EQ(e[0], 0xFF);
  EXPECT_EQ(e[255], 0x01);
}

TEST(Cobs, EncodeRefusesASmallBuffer) {
  const std::uint8_t payload[3] = {1, 0, 2};
  std::uint8_t out[5] = {};
  EXPECT_EQ(core::link::CobsEncode(payload, 3, out, 4), 0u);
  EXPECT_EQ(core::link::CobsEncode(payload, 3, out, 5), 5u);
}

TEST(Cobs, RandomPayloadsRoundTripThroughEncodeAndDecode) {
  std::mt19937 rng(1234);
  for (int round = 0; round < 2000; ++round) {
    std::vector<std::uint8_t> p(rng() % 600);
    const unsigned zero_odds = rng() % 4;  // from no zeros to mostly zeros
    for (auto& b : p) b = (rng() % 4 < zero_odds) ? 0 : static_cast<std::uint8_t>(1 + rng() % 255);
    const auto e = Encode(p);
    ASSERT_EQ(std::count(e.begin(), e.end() - 1, 0), 0);
    std::vector<std::uint8_t> back(p.size() + 8);
    const std::ptrdiff_t n = core::link::CobsDecode(e.data(), e.size() - 1, back.data(), back.size());
    ASSERT_EQ(n, static_cast<std::ptrdiff_t>(p.size()));
    back.resize(p.size());
    ASSERT_EQ(back, p);
  }
}

TEST(Cobs, DeframerDeliversRandomFramesBackToBack) {
  std::mt19937 rng(99);
  std::vector<std::vector<std::uint8_t>> sent;
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 300; ++i) {
    std::vector<std::uint8_t> p(rng() % (core::link::kCobsMaxPayloadBytes + 1));
    for (auto& b : p) b = (rng() % 3 == 0) ? 0 : static_cast<std::uint8_t>(rng());
    const auto e = Encode(p);
    stream.insert(stream.end(), e.begin(), e.end());
    sent.push_back(p);
  }
  CobsDeframer d;
  EXPECT_EQ(Feed(d, stream), sent);
  EXPECT_EQ(d.frames(), 300u);
  EXPECT_EQ(d.dropped() + d.oversize(), 0u);
}

TEST(Cobs, ResynchronisesAfterGarbage) {
  const std::vector<std::uint8_t> p = {1, 2, 0, 3, 0, 0, 4};
  const auto e = Encode(p);
  // Joined mid-frame: the tail of a frame, then good frames.
  std::vector<std::uint8_t> stream = {0x07, 0x55, 0x66, 0x00};
  stream.insert(stream.end(), e.begin(), e.end());
  stream.insert(stream.end(), e.begin(), e.end());
  CobsDeframer d;
  const auto frames = Feed(d, stream);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0], p);
  EXPECT_EQ(d.dropped(), 1u);
  // Idle delimiters between frames are no frames and no errors.
  const auto idle = Feed(d, {0x00, 0x00, 0x00});
  EXPECT_TRUE(idle.empty());
  EXPECT_EQ(d.dropped(), 1u);
}

TEST(Cobs, TruncatedFrameIsDroppedAndTheNextOneSurvives) {
  const std::vector<std::uint8_t> p(40, 0x5A);
  const auto e = Encode(p);
  std::vector<std::uint8_t> stream(e.begin(), e.begin() + 20);  // cut: the code byte promises 40
  stream.push_back(0x00);
  stream.insert(stream.end(), e.begin(), e.end());
  CobsDeframer d;
  const auto frames = Feed(d, stream);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], p);
  EXPECT_EQ(d.dropped(), 1u);
  EXPECT_EQ(d.frames(), 1u);
}

TEST(Cobs, OversizeFrameIsCountedNeverStoredAndTheNextOneSurvives) {
  std::vector<std::uint8_t> stream(5000, 0x33);  // one endless frame
  stream.push_back(0x00);
  const std::vector<std::uint8_t> p = {9, 0, 9};
  const auto e = Encode(p);
  stream.insert(stream.end(), e.begin(), e.end());
  CobsDeframer d;
  const auto frames = Feed(d, stream);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], p);
  EXPECT_EQ(d.oversize(), 1u);
  // A payload one byte over the limit is oversize too, one at the limit is not.
  CobsDeframer d2;
  const auto over = Encode(std::vector<std::uint8_t>(core::link::kCobsMaxPayloadBytes + 1, 7));
  const auto at = Encode(std::vector<std::uint8_t>(core::link::kCobsMaxPayloadBytes, 7));
  std::vector<std::uint8_t> s2(over);
  s2.insert(s2.end(), at.begin(), at.end());
  EXPECT_EQ(Feed(d2, s2).size(), 1u);
  EXPECT_EQ(d2.oversize(), 1u);
}

TEST(Cobs, DecodeRefusesMalformedInput) {
  std::uint8_t out[8];
  const std::uint8_t inner_zero[] = {0x03, 0x11, 0x00};
  EXPECT_EQ(core::link::CobsDecode(inner_zero, 3, out, 8), -1);
  const std::uint8_t past_end[] = {0x05, 0x11};
  EXPECT_EQ(core::link::CobsDecode(past_end, 2, out, 8), -1);
  const std::uint8_t too_long[] = {0x04, 1, 2, 3};
  EXPECT_EQ(core::link::CobsDecode(too_long, 4, out, 2), -1);
  EXPECT_EQ(core::link::CobsDecode(too_long, 4, out, 3), 3);
}

}  // namespace

namespace {

// The UART path end to end: command frames COBS-encoded into one stream with
// line noise between them; the deframer's payloads go to the frame decoder.
TEST(Cobs, CarriesCommandFramesThroughNoise) {
  std::vector<std::uint8_t> stream = {0x13, 0x37, 0x00};  // noise, then a delimiter
  for (std::uint32_t s = 1; s <= 5; ++s) {
    core::link::CommandFrame f{};
    f.command = core::OperatorCommand{0, 0, static_cast<std::int16_t>(s), 0, false};
    f.sequence = s;
    std::uint8_t raw[core::link::kCommandFrameBytes];
    core::link::EncodeCommandFrame(f, raw);
    const auto e = Encode(std::vector<std::uint8_t>(raw, raw + sizeof(raw)));
    stream.insert(stream.end(), e.begin(), e.end());
  }
  CobsDeframer d;
  const auto frames = Feed(d, stream);
  ASSERT_EQ(frames.size(), 5u);
  for (std::uint32_t s = 1; s <= 5; ++s) {
    core::link::CommandFrame back{};
    ASSERT_EQ(core::link::DecodeCommandFrame(frames[s - 1].data(), frames[s - 1].size(), back),
              core::link::FrameVerdict::kOk);
    EXPECT_EQ(back.sequence, s);
    EXPECT_EQ(back.command.lift, static_cast<std::int16_t>(s));
  }
  EXPECT_EQ(d.dropped(), 1u);
}

}  // namespace
