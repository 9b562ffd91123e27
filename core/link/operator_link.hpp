// The controller's end of the operator link: every frame the transport
// received this cycle goes through the link monitor, and the cycle takes its
// command and the link's report from here. One path: the scripted operator,
// UDP on the host and the UART on the boards all hand their frames to
// Receive, so the demo and the tests run the same decoder a real link does.
//
// Between good frames the command of the last good one stands (a 50 Hz
// station under a 100 Hz cycle sends every other cycle); the link's timeout
// bounds how long it can stand, and a timed-out or degraded link latches a
// fault in the step (core/cycle/safe_state.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/link/link_frame.hpp"
#include "core/link/link_monitor.hpp"

namespace core::link {

// At most this many frames are taken per cycle; the rest wait in the
// transport for the next one. A station sends at most one per cycle, so a
// burst beyond it is a flood, and the cycle's cost stays bounded.
inline constexpr std::uint32_t kMaxFramesPerCycle = 4;
// A receive buffer larger than any frame: a longer datagram arrives cut to
// this size, which the decoder refuses by its size.
inline constexpr std::size_t kReceiveBufferBytes = 64;

class OperatorLink {
 public:
  // Forgets every frame and counter.
  void Configure(const LinkConfig& config);

  // One frame of `size` bytes, received at now_us.
  FrameEvent Receive(const std::uint8_t* bytes, std::size_t size, std::uint64_t now_us);
  // The transport reported a failure instead of a frame: a frame was damaged
  // or lost on the way, counted as corruption (and in the degraded window).
  void TransportFault(std::uint64_t now_us) { static_cast<void>(Receive(nullptr, 0, now_us)); }

  // The link as the cycle at now_us sees it.
  LinkReport Report(std::uint64_t now_us) const;
  // The last good frame's command; all zero before the first one.
  const OperatorCommand& command() const { return command_; }
  const LinkMonitor& monitor() const { return monitor_; }

 private:
  LinkMonitor monitor_{LinkConfig{}};
  OperatorCommand command_{};
};

// The return frame of a cycle, from its telemetry record.
ReturnFrame MakeReturnFrame(const TelemetryRecord& record, std::uint32_t machine_id);

}  // namespace core::link
