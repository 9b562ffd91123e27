// The telemetry byte layout (core/cycle/telemetry_codec.hpp): exactly
// kTelemetryBytes written, nothing beyond, every field little-endian at its
// offset, and the hex text.
//
// The layout follows TelemetryRecord's declaration order (the header gives
// only the sizes, in kTelemetryBytes' sum); the offsets asserted here are:
//   0 cycle u32 | 4 time_us u64 | 12 measured 4 x i32 | 28 setpoint 4 x i32 |
//   44 reach, 46 swing, 48 lift, 50 curl (i16 as u16) | 52 acknowledge u8 |
//   53 commanded 3 x i32 | 65 filtered 3 x i32 | 77 link clearances 8 x i32 |
//   109 manipulator clearance i32 | 113 outcome u8 | 114 lambda bits u8
//   (x 1, y 2, z 4) | 115 status u8 | 116 fault u8 | 117 voxel_reads u32 |
//   121 contact_spheres u32 | 125 clearance_passes u8 | 126 link state u8 |
//   127 last good age u32 | 131 last sequence u32 | 135 link counters 9 x u32
//   (good, corruption, repetition, loss, wrong order, insertion, delay,
//   masquerade, addressing) | 171 approach scale u16 | 173 link zones u16
//   (link l in bits 2l .. 2l + 1) | 175 self clearance i32 | 179 self pair u8 | 180 end.
#include "core/cycle/telemetry_codec.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace {

constexpr std::uint8_t kCanary = 0xA5;

static_assert(core::kTelemetryBytes == 180);

core::TelemetryRecord Sample() {
  core::TelemetryRecord r{};
  r.cycle = 0x01020304u;
  r.time_us = 0x1122334455667788ull;
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
    r.measured.q[j] = {static_cast<std::int32_t>(0x10000000 + static_cast<std::int32_t>(j))};
    r.setpoint.q[j] = {-static_cast<std::int32_t>(j) - 2};
  }
  r.command = {-1000, 1000, -1, 7, true};
  r.commanded_um = {100000, -200000, 300000};
  r.filtered_um = {0, -200000, INT32_MIN};
  for (std::uint32_t l = 0; l < core::kMaxLinks; ++l) r.link_clearance_um[l] = 1000 * static_cast<std::int32_t>(l) - 3;
  r.link_clearance_um[core::kMaxLinks - 1] = INT32_MAX;
  r.manipulator_clearance_um = -3;
  r.outcome = core::FilterOutcome::kRecheckFailed;
  r.lambda = {true, false, true};
  r.status = core::CycleStatus::kAwaitingNeutral;
  r.fault = core::FaultCode::kWatchdog;
  r.voxel_reads = 0xDEADBEEFu;
  r.contact_spheres = 2048;
  r.clearance_passes = 6;
  r.link.state = core::link::LinkState::kDegraded;
  r.link.last_good_age_us = 0xFFFFFFFFu;
  r.link.last_sequence = 0x80000001u;
  r.link.counters = {1, 2, 3, 4, 5, 6, 7, 8, 0xFFFFFFFEu};
  r.approach_scale = 0x0102;
  r.link_zones = 0xA4E1;
  r.self_clearance_um = -123456;
  r.self_pair = 19;
  return r;
}

struct Guarded {
  std::uint8_t before[16];
  std::uint8_t bytes[core::kTelemetryBytes];
  std::uint8_t after[16];
};

std::uint32_t U32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}
std::int32_t I32(const std::uint8_t* p) { return static_cast<std::int32_t>(U32(p)); }
std::uint16_t U16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | p[1] << 8); }

TEST(TelemetryCodec, WritesExactlyItsBytesAndNothingBeyond) {
  const core::TelemetryRecord r = Sample();
  Guarded a{};
  Guarded b{};
  std::memset(&a, kCanary, sizeof a);
  std::memset(&b, static_cast<std::uint8_t>(~kCanary), sizeof b);
  core::EncodeTelemetry(r, a.bytes);
  core::EncodeTelemetry(r, b.bytes);
  for (const std::uint8_t c : a.before) EXPECT_EQ(c, kCanary);
  for (const std::uint8_t c : a.after) EXPECT_EQ(c, kCanary);
  for (const std::uint8_t c : b.after) EXPECT_EQ(c, static_cast<std::uint8_t>(~kCanary));
  // Whatever was in the buffer, the result is the same: every byte written.
  EXPECT_EQ(std::memcmp(a.bytes, b.bytes, core::kTelemetryBytes), 0);
}

TEST(TelemetryCodec, EveryFieldAtItsOffsetLittleEndian) {
  const core::TelemetryRecord r = Sample();
  std::uint8_t b[core::kTelemetryBytes];
  core::EncodeTelemetry(r, b);
  EXPECT_EQ(U32(b + 0), r.cycle);
  EXPECT_EQ(b[0], 0x04);  // little-endian
  EXPECT_EQ(U32(b + 4), 0x55667788u);
  EXPECT_EQ(U32(b + 8), 0x11223344u);
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
    EXPECT_EQ(I32(b + 12 + 4 * j), r.measured.q[j].raw) << j;
    EXPECT_EQ(I32(b + 28 + 4 * j), r.setpoint.q[j].raw) << j;
  }
  EXPECT_EQ(U16(b + 44), 0xFC18);  // -1000 as two's complement
  EXPECT_EQ(static_cast<std::int16_t>(U16(b + 44)), -1000);
  EXPECT_EQ(static_cast<std::int16_t>(U16(b + 46)), 1000);
  EXPECT_EQ(static_cast<std::int16_t>(U16(b + 48)), -1);
  EXPECT_EQ(static_cast<std::int16_t>(U16(b + 50)), 7);
  EXPECT_EQ(b[52], 1);
  EXPECT_EQ(I32(b + 53), 100000);
  EXPECT_EQ(I32(b + 57), -200000);
  EXPECT_EQ(I32(b + 61), 300000);
  EXPECT_EQ(I32(b + 65), 0);
  EXPECT_EQ(I32(b + 69), -200000);
  EXPECT_EQ(I32(b + 73), INT32_MIN);
  for (std::uint32_t l = 0; l < core::kMaxLinks; ++l) EXPECT_EQ(I32(b + 77 + 4 * l), r.link_clearance_um[l]) << l;
  EXPECT_EQ(I32(b + 109), -3);
  EXPECT_EQ(b[113], static_cast<std::uint8_t>(core::FilterOutcome::kRecheckFailed));
  EXPECT_EQ(b[114], 1 | 4);
  EXPECT_EQ(b[115], static_cast<std::uint8_t>(core::CycleStatus::kAwaitingNeutral));
  EXPECT_EQ(b[116], static_cast<std::uint8_t>(core::FaultCode::kWatchdog));
  EXPECT_EQ(U32(b + 117), 0xDEADBEEFu);
  EXPECT_EQ(U32(b + 121), 2048u);
  EXPECT_EQ(b[125], 6);
  EXPECT_EQ(b[126], static_cast<std::uint8_t>(core::link::LinkState::kDegraded));
  EXPECT_EQ(U32(b + 127), 0xFFFFFFFFu);
  EXPECT_EQ(U32(b + 131), 0x80000001u);
  for (std::uint32_t i = 0; i < 8; ++i) EXPECT_EQ(U32(b + 135 + 4 * i), i + 1) << "counter " << i;
  EXPECT_EQ(U32(b + 167), 0xFFFFFFFEu);
  EXPECT_EQ(U16(b + 171), 0x0102);
  EXPECT_EQ(U16(b + 173), 0xA4E1);
  EXPECT_EQ(I32(b + 175), -123456);
  EXPECT_EQ(b[179], 19);
}

TEST(TelemetryCodec, LambdaBitsAndAcknowledge) {
  core::TelemetryRecord r{};
  std::uint8_t b[core::kTelemetryBytes];
  const core::LambdaMask masks[] = {
      {false, false, false}, {true, false, false}, {false, true, false}, {false, false, true}, {true, true, true}};
  const std::uint8_t bits[] = {0, 1, 2, 4, 7};
  for (int n = 0; n < 5; ++n) {
    r.lambda = masks[n];
    r.command.acknowledge = n % 2 == 1;
    core::EncodeTelemetry(r, b);
    EXPECT_EQ(b[114], bits[n]);
    EXPECT_EQ(b[52], n % 2);
  }
}

TEST(TelemetryCodec, HexIsLowerCaseTwoDigitsPerByteAndTerminated) {
  std::uint8_t b[core::kTelemetryBytes];
  core::EncodeTelemetry(Sample(), b);
  struct {
    char text[2 * core::kTelemetryBytes + 1];
    char after[8];
  } out;
  std::memset(&out, 'Z', sizeof out);
  core::TelemetryToHex(b, out.text);
  EXPECT_EQ(out.text[2 * core::kTelemetryBytes], '\0');
  for (const char c : out.after) EXPECT_EQ(c, 'Z');
  const std::string hex(out.text);
  ASSERT_EQ(hex.size(), 2 * core::kTelemetryBytes);
  EXPECT_EQ(hex.substr(0, 8), "04030201");  // the cycle, LE
  EXPECT_EQ(hex.find_first_not_of("0123456789abcdef"), std::string::npos);
  for (std::size_t i = 0; i < core::kTelemetryBytes; ++i) {
    ASSERT_EQ(std::stoul(hex.substr(2 * i, 2), nullptr, 16), b[i]) << i;
  }
  // Every byte value round-trips.
  for (int v = 0; v < 256; ++v) {
    std::uint8_t one[core::kTelemetryBytes] = {};
    one[7] = static_cast<std::uint8_t>(v);
    core::TelemetryToHex(one, out.text);
    ASSERT_EQ(std::stoul(std::string(out.text + 14, 2), nullptr, 16), static_cast<unsigned long>(v));
  }
}

}  // namespace
