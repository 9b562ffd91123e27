// stickslip-operator's record of the machine's answers: one JSON object per
// line for each return frame received, good or bad, with the raw bytes in
// hex, and the running totals for the closing summary line.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "core/link/link_frame.hpp"

namespace tools::link {

// Raw bytes beyond this are not logged (a frame is 100 bytes; a datagram may be anything).
inline constexpr std::size_t kMaxLoggedRawBytes = 256;

std::string HexBytes(const std::uint8_t* bytes, std::size_t size);

// One line (no newline): receive time, verdict, every field of a good frame,
// the raw bytes.
std::string ReturnFrameJsonLine(std::uint64_t receive_time_us, const std::uint8_t* bytes, std::size_t size,
                                core::link::FrameVerdict verdict, const core::link::ReturnFrame& frame);

struct ReturnTotals {
  std::uint64_t frames_sent = 0;
  std::uint64_t good_returns = 0;
  std::uint64_t bad_returns = 0;
  std::optional<core::link::ReturnFrame> last;

  // Decodes one received frame, counts it; returns the verdict and sets frame.
  core::link::FrameVerdict Take(const std::uint8_t* bytes, std::size_t size, core::link::ReturnFrame& frame);
  // "frames_sent=.. return_frames_received=.. (good and bad) bad_return_frames=.. last_status=..
  // last_fault=.. last_link_state=.." (the last good frame's; n/a before one).
  std::string SummaryLine() const;
};

}  // namespace tools::link
