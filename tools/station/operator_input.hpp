// The page's input and the command frames the station makes of it. The
// page sends what the operator holds ({"type":"input", deadman, ack, axes})
// at 50 Hz while it has the focus, and {"type":"stop"} when it loses it; the
// station sends one command frame per 20 ms slot, and none at all when the
// page has gone quiet, so the controller's link timeout stops the machine.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/link/link_frame.hpp"

namespace tools::station {

// Input older than this is no input: the page froze, lost its connection or
// its tab was hidden (browsers throttle hidden tabs' timers).
inline constexpr std::uint64_t kInputFreshUs = 150'000;
inline constexpr std::size_t kMaxPageMessageBytes = 1024;

struct OperatorInput {
  bool deadman = false;
  bool acknowledge = false;
  std::array<double, 4> axes{};  // reach, swing, lift, curl in [-1, 1]
};

// Parses one page message. Returns "" for an input, "stop" for a stop,
// or an error (what was wrong, what was expected); the input is unchanged then.
std::string ParsePageMessage(const std::string& text, OperatorInput& input, bool& stop);

// The command the frame carries: nothing moves without the dead-man; the
// acknowledgement goes at neutral (the controller clears a fault only there).
core::OperatorCommand CommandOf(const OperatorInput& input);

class CommandSource {
 public:
  CommandSource(std::uint32_t source_id, std::uint32_t destination_id)
      : source_id_(source_id), destination_id_(destination_id) {}

  void OnInput(const OperatorInput& input, std::uint64_t now_us, std::uint64_t client);
  // Stops the commands (the page lost focus or closed) until the next input.
  void Stop(std::uint64_t client);

  // The frame for this slot, or false when nothing is to be sent.
  bool NextFrame(std::uint64_t now_us, std::uint8_t (&out)[core::link::kCommandFrameBytes]);

  bool sending() const { return sending_; }
  std::uint64_t frames_sent() const { return frames_; }
  const OperatorInput& input() const { return input_; }
  std::uint64_t driver() const { return driver_; }

 private:
  std::uint32_t source_id_;
  std::uint32_t destination_id_;
  OperatorInput input_;
  std::uint64_t input_us_ = 0;
  bool has_input_ = false;
  std::uint64_t driver_ = 0;  // the page whose input counts (the last one to send)
  std::uint32_t sequence_ = 0;
  std::uint64_t frames_ = 0;
  bool sending_ = false;
};

}  // namespace tools::station
