// The link's frames (core/link/link_frame.hpp): the byte layout of
// docs/link-format.md, round trips, and every verdict of the decoders.
#include "core/link/link_frame.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "core/link/safety_crc.hpp"

namespace {

using core::link::CommandFrame;
using core::link::FrameVerdict;
using core::link::kCommandFrameBytes;
using core::link::kReturnFrameBytes;

CommandFrame Sample() {
  CommandFrame f{};
  f.command = core::OperatorCommand{-1000, 250, 1000, -3, true};
  f.sequence = 0x01020304u;
  f.source_id = 0xA1B2C3D4u;
  f.destination_id = 0x0BADF00Du;
  f.timestamp_us = 0x1122334455667788ull;
  return f;
}

std::vector<std::uint8_t> Encoded(const CommandFrame& f) {
  std::uint8_t out[kCommandFrameBytes];
  core::link::EncodeCommandFrame(f, out);
  return std::vector<std::uint8_t>(out, out + kCommandFrameBytes);
}

// Rewrites the CRC after an edit, so the decoder reaches the later checks.
void Reseal(std::vector<std::uint8_t>& b) {
  const std::uint32_t crc = core::link::SafetyCrc(b.data(), kCommandFrameBytes - 4);
  for (int i = 0; i < 4; ++i)
    b[kCommandFrameBytes - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
}

std::uint32_t Le32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 24);
}

FrameVerdict Decode(const std::vector<std::uint8_t>& b, CommandFrame& out) {
  return core::link::DecodeCommandFrame(b.data(), b.size(), out);
}

TEST(CommandFrame, LayoutIsTheDocumentedOne) {
  const auto b = Encoded(Sample());
  ASSERT_EQ(b.size(), 40u);
  const std::uint8_t expected[36] = {
      'S',  'S',  'O',  'L',  1,    0,    1,    0,      // magic, version 1, buttons: acknowledge
      0x18, 0xFC, 0xFA, 0x00, 0xE8, 0x03, 0xFD, 0xFF,   // -1000, 250, 1000, -3
      0x04, 0x03, 0x02, 0x01,                           // sequence
      0xD4, 0xC3, 0xB2, 0xA1,                           // source
      0x0D, 0xF0, 0xAD, 0x0B,                           // destination
      0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11};  // timestamp µs
  EXPECT_EQ(std::memcmp(b.data(), expected, sizeof(expected)), 0);
  const std::uint32_t crc = core::link::SafetyCrc(b.data(), 36);
  EXPECT_EQ(Le32(b.data() + 36), crc);
}

TEST(CommandFrame, RoundTripsRandomFrames) {
  std::mt19937 rng(7);
  auto u32 = [&] { return static_cast<std::uint32_t>(rng()); };
  for (int i = 0; i < 500; ++i) {
    CommandFrame f{};
    auto axis = [&] { return static_cast<std::int16_t>(static_cast<int>(rng() % 2001) - 1000); };
    f.command = core::OperatorCommand{axis(), axis(), axis(), axis(), (rng() & 1u) != 0};
    f.sequence = u32();
    f.source_id = u32();
    f.destination_id = u32();
    f.timestamp_us = (std::uint64_t{rng()} << 32) | rng();
    CommandFrame back{};
    ASSERT_EQ(Decode(Encoded(f), back), FrameVerdict::kOk);
    ASSERT_EQ(back, f);
  }
}

TEST(CommandFrame, WrongSizeForEveryOtherLengthAndNull) {
  auto b = Encoded(Sample());
  b.resize(64, 0);
  CommandFrame out = Sample();
  for (std::size_t n = 0; n < b.size(); ++n) {
    if (n == kCommandFrameBytes) continue;
    EXPECT_EQ(core::link::DecodeCommandFrame(b.data(), n, out), FrameVerdict::kWrongSize) << n;
    EXPECT_EQ(out, CommandFrame{});
  }
  EXPECT_EQ(core::link::DecodeCommandFrame(nullptr, kCommandFrameBytes, out), FrameVerdict::kWrongSize);
}

TEST(CommandFrame, BadMagicAndBadVersion) {
  CommandFrame out{};
  auto b = Encoded(Sample());
  b[2] = 'X';
  Reseal(b);
  EXPECT_EQ(Decode(b, out), FrameVerdict::kBadMagic);
  b = Encoded(Sample());
  b[4] = 2;
  Reseal(b);
  EXPECT_EQ(Decode(b, out), FrameVerdict::kBadVersion);
  EXPECT_EQ(out, CommandFrame{});
}

TEST(CommandFrame, EveryFlippedBitIsRefused) {
  const auto good = Encoded(Sample());
  for (std::size_t bit = 0; bit < 8 * kCommandFrameBytes; ++bit) {
    auto b = good;
    b[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    CommandFrame out{};
    const FrameVerdict v = Decode(b, out);
    // The CRC fails for every flip; the earlier checks win where they fail too.
    if (bit < 32) {
      EXPECT_EQ(v, FrameVerdict::kBadMagic) << "bit " << bit;
    } else if (bit < 48) {
      EXPECT_EQ(v, FrameVerdict::kBadVersion) << "bit " << bit;
    } else {
      EXPECT_EQ(v, FrameVerdict::kBadCrc) << "bit " << bit;
    }
  }
}

TEST(CommandFrame, ReservedButtonBitsMustBeZero) {
  for (std::size_t bit = 1; bit < 16; ++bit) {
    auto b = Encoded(Sample());
    b[6 + bit / 8] |= static_cast<std::uint8_t>(1u << (bit % 8));
    Reseal(b);
    CommandFrame out{};
    EXPECT_EQ(Decode(b, out), FrameVerdict::kReservedNonzero) << "bit " << bit;
  }
}

TEST(CommandFrame, AxesOutsideMinusToPlusThousandAreRefused) {
  for (std::size_t axis = 0; axis < 4; ++axis) {
    for (const std::int16_t v : {std::int16_t{1001}, std::int16_t{-1001}, std::int16_t{32767}, std::int16_t{-32768}}) {
      auto b = Encoded(Sample());
      b[8 + 2 * axis] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(v));
      b[9 + 2 * axis] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) >> 8);
      Reseal(b);
      CommandFrame out{};
      EXPECT_EQ(Decode(b, out), FrameVerdict::kAxisOutOfRange) << axis << " " << v;
    }
  }
}

TEST(CommandFrame, VerdictNamesAreDistinct) {
  EXPECT_STREQ(core::link::FrameVerdictName(FrameVerdict::kBadCrc), "bad_crc");
  EXPECT_STREQ(core::link::FrameVerdictName(FrameVerdict::kAxisOutOfRange), "axis_out_of_range");
}

core::link::ReturnFrame SampleReturn() {
  core::link::ReturnFrame r{};
  r.machine_id = 0x0BADF00Du;
  r.last_sequence = 77;
  r.status = core::CycleStatus::kSafeState;
  r.fault = core::FaultCode::kOperatorFault;
  r.link_state = core::link::LinkState::kDegraded;
  r.manipulator_clearance_um = -12345;
  for (std::size_t i = 0; i < core::kMaxLinks; ++i) r.link_clearance_um[i] = static_cast<std::int32_t>(1000 * i + 1);
  r.counters = core::link::LinkCounters{1, 2, 3, 4, 5, 6, 7, 8, 9};
  r.last_good_age_us = 0xDEADBEEFu;
  return r;
}

TEST(ReturnFrame, RoundTripsAndHasItsOwnMagicAndCrc) {
  std::uint8_t b[kReturnFrameBytes];
  core::link::EncodeReturnFrame(SampleReturn(), b);
  EXPECT_EQ(std::memcmp(b, "SSLR", 4), 0);
  EXPECT_EQ(b[6], 2);      // kSafeState
  EXPECT_EQ(b[8], 1);      // kDegraded
  EXPECT_EQ(b[56], 1);     // counters begin with good
  EXPECT_EQ(b[92], 0xEF);  // the age
  const std::uint32_t crc = core::link::SafetyCrc(b, 96);
  EXPECT_EQ(Le32(b + 96), crc);
  core::link::ReturnFrame back{};
  ASSERT_EQ(core::link::DecodeReturnFrame(b, sizeof(b), back), FrameVerdict::kOk);
  EXPECT_EQ(back, SampleReturn());
  // A command frame's decoder refuses it, and the other way round.
  CommandFrame cmd{};
  EXPECT_EQ(core::link::DecodeCommandFrame(b, kCommandFrameBytes, cmd), FrameVerdict::kBadMagic);
  const auto c = Encoded(Sample());
  EXPECT_EQ(core::link::DecodeReturnFrame(c.data(), c.size(), back), FrameVerdict::kWrongSize);
}

TEST(ReturnFrame, CorruptionAndReservedBytesAreRefused) {
  std::uint8_t b[kReturnFrameBytes];
  core::link::EncodeReturnFrame(SampleReturn(), b);
  core::link::ReturnFrame back{};
  b[50] ^= 0x10;
  EXPECT_EQ(core::link::DecodeReturnFrame(b, sizeof(b), back), FrameVerdict::kBadCrc);
  EXPECT_EQ(back, core::link::ReturnFrame{});
  core::link::EncodeReturnFrame(SampleReturn(), b);
  b[10] = 1;
  const std::uint32_t crc = core::link::SafetyCrc(b, 96);
  for (int i = 0; i < 4; ++i) b[96 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  EXPECT_EQ(core::link::DecodeReturnFrame(b, sizeof(b), back), FrameVerdict::kReservedNonzero);
}

}  // namespace
