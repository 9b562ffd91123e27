#include "core/link/link_frame.hpp"

#include "core/link/link_bytes.hpp"
#include "core/link/safety_crc.hpp"

namespace core::link {
namespace {

namespace return_offset {
constexpr std::size_t kMagic = 0;
constexpr std::size_t kVersion = 4;
constexpr std::size_t kStatus = 6;
constexpr std::size_t kFault = 7;
constexpr std::size_t kLinkState = 8;
constexpr std::size_t kReserved = 9;  // 3 bytes, 0
constexpr std::size_t kMachineId = 12;
constexpr std::size_t kLastSequence = 16;
constexpr std::size_t kManipulatorClearance = 20;
constexpr std::size_t kLinkClearances = 24;                                      // kMaxLinks x i32
constexpr std::size_t kCounters = kLinkClearances + std::size_t{4} * kMaxLinks;  // 9 x u32
constexpr std::size_t kLastGoodAge = kCounters + std::size_t{4} * 9;
constexpr std::size_t kCrc = kLastGoodAge + 4;
}  // namespace return_offset
static_assert(return_offset::kCrc + 4 == kReturnFrameBytes);
static_assert(command_offset::kCrc + 4 == kCommandFrameBytes);

constexpr unsigned OutOfRange(std::int16_t v) { return (v < -kAxisLimitPerMille || v > kAxisLimitPerMille) ? 1u : 0u; }

// The first failure in the documented order; every flag was computed before.
constexpr FrameVerdict FirstFailure(bool magic_ok, bool version_ok, bool crc_ok, bool reserved_ok, bool axes_ok) {
  if (!magic_ok) return FrameVerdict::kBadMagic;
  if (!version_ok) return FrameVerdict::kBadVersion;
  if (!crc_ok) return FrameVerdict::kBadCrc;
  if (!reserved_ok) return FrameVerdict::kReservedNonzero;
  if (!axes_ok) return FrameVerdict::kAxisOutOfRange;
  return FrameVerdict::kOk;
}

// The counters in their frame order.
void WriteCounters(std::uint8_t* p, const LinkCounters& c) {
  const std::uint32_t values[9] = {c.good,      c.corruption, c.repetition, c.loss,      c.wrong_order,
                                   c.insertion, c.delay,      c.masquerade, c.addressing};
  for (std::size_t i = 0; i < 9; ++i) le::WriteU32(p + 4 * i, values[i]);
}

LinkCounters ReadCounters(const std::uint8_t* p) {
  LinkCounters c{};
  std::uint32_t* const fields[9] = {&c.good,      &c.corruption, &c.repetition, &c.loss,      &c.wrong_order,
                                    &c.insertion, &c.delay,      &c.masquerade, &c.addressing};
  for (std::size_t i = 0; i < 9; ++i) *fields[i] = le::ReadU32(p + 4 * i);
  return c;
}

}  // namespace

const char* FrameVerdictName(FrameVerdict verdict) {
  switch (verdict) {
    case FrameVerdict::kOk: return "ok";
    case FrameVerdict::kWrongSize: return "wrong_size";
    case FrameVerdict::kBadMagic: return "bad_magic";
    case FrameVerdict::kBadVersion: return "bad_version";
    case FrameVerdict::kBadCrc: return "bad_crc";
    case FrameVerdict::kReservedNonzero: return "reserved_nonzero";
    case FrameVerdict::kAxisOutOfRange: return "axis_out_of_range";
  }
  return "unknown";
}

const char* LinkStateName(LinkState state) {
  switch (state) {
    case LinkState::kOk: return "ok";
    case LinkState::kDegraded: return "degraded";
    case LinkState::kTimedOut: return "timed_out";
  }
  return "unknown";
}

void EncodeCommandFrame(const CommandFrame& frame, std::uint8_t (&out)[kCommandFrameBytes]) {
  namespace o = command_offset;
  le::WriteU32(out + o::kMagic, kCommandMagic);
  le::WriteU16(out + o::kVersion, kLinkFormatVersion);
  le::WriteU16(out + o::kButtons, frame.command.acknowledge ? kButtonAcknowledge : std::uint16_t{0});
  le::WriteI16(out + o::kAxes + 0, frame.command.reach);
  le::WriteI16(out + o::kAxes + 2, frame.command.swing);
  le::WriteI16(out + o::kAxes + 4, frame.command.lift);
  le::WriteI16(out + o::kAxes + 6, frame.command.curl);
  le::WriteU32(out + o::kSequence, frame.sequence);
  le::WriteU32(out + o::kSourceId, frame.source_id);
  le::WriteU32(out + o::kDestinationId, frame.destination_id);
  le::WriteU64(out + o::kTimestampUs, frame.timestamp_us);
  le::WriteU32(out + o::kCrc, SafetyCrc(out, o::kCrc));
}

FrameVerdict DecodeCommandFrame(const std::uint8_t* bytes, std::size_t size, CommandFrame& out) {
  namespace o = command_offset;
  out = CommandFrame{};
  if (bytes == nullptr || size != kCommandFrameBytes) return FrameVerdict::kWrongSize;
  const bool magic_ok = le::ReadU32(bytes + o::kMagic) == kCommandMagic;
  const bool version_ok = le::ReadU16(bytes + o::kVersion) == kLinkFormatVersion;
  const bool crc_ok = SafetyCrc(bytes, o::kCrc) == le::ReadU32(bytes + o::kCrc);
  const std::uint16_t buttons = le::ReadU16(bytes + o::kButtons);
  const bool reserved_ok = (buttons & static_cast<std::uint16_t>(~kButtonAcknowledge)) == 0;
  const std::int16_t reach = le::ReadI16(bytes + o::kAxes + 0);
  const std::int16_t swing = le::ReadI16(bytes + o::kAxes + 2);
  const std::int16_t lift = le::ReadI16(bytes + o::kAxes + 4);
  const std::int16_t curl = le::ReadI16(bytes + o::kAxes + 6);
  // A sum rather than &&: every axis is checked, whatever the first one holds.
  const bool axes_ok = OutOfRange(reach) + OutOfRange(swing) + OutOfRange(lift) + OutOfRange(curl) == 0;
  const FrameVerdict verdict = FirstFailure(magic_ok, version_ok, crc_ok, reserved_ok, axes_ok);
  if (verdict != FrameVerdict::kOk) return verdict;
  out.command = OperatorCommand{reach, swing, lift, curl, (buttons & kButtonAcknowledge) != 0};
  out.sequence = le::ReadU32(bytes + o::kSequence);
  out.source_id = le::ReadU32(bytes + o::kSourceId);
  out.destination_id = le::ReadU32(bytes + o::kDestinationId);
  out.timestamp_us = le::ReadU64(bytes + o::kTimestampUs);
  return FrameVerdict::kOk;
}

void EncodeReturnFrame(const ReturnFrame& frame, std::uint8_t (&out)[kReturnFrameBytes]) {
  namespace o = return_offset;
  le::WriteU32(out + o::kMagic, kReturnMagic);
  le::WriteU16(out + o::kVersion, kLinkFormatVersion);
  out[o::kStatus] = static_cast<std::uint8_t>(frame.status);
  out[o::kFault] = static_cast<std::uint8_t>(frame.fault);
  out[o::kLinkState] = static_cast<std::uint8_t>(frame.link_state);
  for (std::size_t i = 0; i < 3; ++i) out[o::kReserved + i] = 0;
  le::WriteU32(out + o::kMachineId, frame.machine_id);
  le::WriteU32(out + o::kLastSequence, frame.last_sequence);
  le::WriteI32(out + o::kManipulatorClearance, frame.manipulator_clearance_um);
  for (std::size_t i = 0; i < kMaxLinks; ++i)
    le::WriteI32(out + o::kLinkClearances + 4 * i, frame.link_clearance_um[i]);
  WriteCounters(out + o::kCounters, frame.counters);
  le::WriteU32(out + o::kLastGoodAge, frame.last_good_age_us);
  le::WriteU32(out + o::kCrc, SafetyCrc(out, o::kCrc));
}

FrameVerdict DecodeReturnFrame(const std::uint8_t* bytes, std::size_t size, ReturnFrame& out) {
  namespace o = return_offset;
  out = ReturnFrame{};
  if (bytes == nullptr || size != kReturnFrameBytes) return FrameVerdict::kWrongSize;
  const bool magic_ok = le::ReadU32(bytes + o::kMagic) == kReturnMagic;
  const bool version_ok = le::ReadU16(bytes + o::kVersion) == kLinkFormatVersion;
  const bool crc_ok = SafetyCrc(bytes, o::kCrc) == le::ReadU32(bytes + o::kCrc);
  const bool reserved_ok = (bytes[o::kReserved] | bytes[o::kReserved + 1] | bytes[o::kReserved + 2]) == 0;
  const FrameVerdict verdict = FirstFailure(magic_ok, version_ok, crc_ok, reserved_ok, true);
  if (verdict != FrameVerdict::kOk) return verdict;
  out.status = static_cast<CycleStatus>(bytes[o::kStatus]);
  out.fault = static_cast<FaultCode>(bytes[o::kFault]);
  out.link_state = static_cast<LinkState>(bytes[o::kLinkState]);
  out.machine_id = le::ReadU32(bytes + o::kMachineId);
  out.last_sequence = le::ReadU32(bytes + o::kLastSequence);
  out.manipulator_clearance_um = le::ReadI32(bytes + o::kManipulatorClearance);
  for (std::size_t i = 0; i < kMaxLinks; ++i)
    out.link_clearance_um[i] = le::ReadI32(bytes + o::kLinkClearances + 4 * i);
  out.counters = ReadCounters(bytes + o::kCounters);
  out.last_good_age_us = le::ReadU32(bytes + o::kLastGoodAge);
  return FrameVerdict::kOk;
}

}  // namespace core::link
