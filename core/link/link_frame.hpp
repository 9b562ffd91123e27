// The operator link's frames (docs/link-format.md): the command frame from
// the operator station and the return frame from the machine. Fixed size,
// little-endian, versioned, each closed by a safety CRC-32 over every byte
// before it. The decoder trusts no length and no field.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/link/link_state.hpp"
#include "core/model/sphere_model.hpp"

namespace core::link {

inline constexpr std::uint32_t kCommandMagic = 0x4C4F5353u;  // bytes "SSOL"
inline constexpr std::uint32_t kReturnMagic = 0x524C5353u;   // bytes "SSLR"
inline constexpr std::uint16_t kLinkFormatVersion = 1;
inline constexpr std::size_t kCommandFrameBytes = 40;
inline constexpr std::size_t kReturnFrameBytes = 100;
inline constexpr std::int16_t kAxisLimitPerMille = 1000;
inline constexpr std::uint16_t kButtonAcknowledge = 0x0001u;  // every other button bit is reserved, 0

namespace command_offset {
inline constexpr std::size_t kMagic = 0;
inline constexpr std::size_t kVersion = 4;
inline constexpr std::size_t kButtons = 6;
inline constexpr std::size_t kAxes = 8;  // reach, swing, lift, curl: i16 each
inline constexpr std::size_t kSequence = 16;
inline constexpr std::size_t kSourceId = 20;
inline constexpr std::size_t kDestinationId = 24;
inline constexpr std::size_t kTimestampUs = 28;  // u64
inline constexpr std::size_t kCrc = 36;
}  // namespace command_offset

struct CommandFrame {
  OperatorCommand command;
  std::uint32_t sequence;
  std::uint32_t source_id;       // the operator station
  std::uint32_t destination_id;  // the machine ID of the table image
  std::uint64_t timestamp_us;    // the sender's clock

  friend constexpr bool operator==(const CommandFrame&, const CommandFrame&) = default;
};

// What the decoder found; the first failing check in this order wins.
enum class FrameVerdict : std::uint8_t {
  kOk = 0,
  kWrongSize,
  kBadMagic,
  kBadVersion,
  kBadCrc,
  kReservedNonzero,
  kAxisOutOfRange,
};

const char* FrameVerdictName(FrameVerdict verdict);

// Writes exactly kCommandFrameBytes, the CRC included.
void EncodeCommandFrame(const CommandFrame& frame, std::uint8_t (&out)[kCommandFrameBytes]);

// `out` is all zero unless the verdict is kOk. For a frame of the right size
// the work is the same whatever its content: the CRC runs over every byte and
// every check runs, the verdict picks the first failure afterwards.
FrameVerdict DecodeCommandFrame(const std::uint8_t* bytes, std::size_t size, CommandFrame& out);

struct ReturnFrame {
  std::uint32_t machine_id;
  std::uint32_t last_sequence;  // of the last good command frame
  CycleStatus status;
  FaultCode fault;  // the latched fault
  LinkState link_state;
  std::int32_t manipulator_clearance_um;
  std::int32_t link_clearance_um[kMaxLinks];
  LinkCounters counters;
  std::uint32_t last_good_age_us;  // saturates at 0xFFFFFFFF

  friend constexpr bool operator==(const ReturnFrame&, const ReturnFrame&) = default;
};

void EncodeReturnFrame(const ReturnFrame& frame, std::uint8_t (&out)[kReturnFrameBytes]);

// For the operator station and the tests; the same rules as for a command
// frame (no axes: kAxisOutOfRange never comes). Status and fault bytes are
// taken as they come: the station shows codes it does not know as numbers.
FrameVerdict DecodeReturnFrame(const std::uint8_t* bytes, std::size_t size, ReturnFrame& out);

}  // namespace core::link
