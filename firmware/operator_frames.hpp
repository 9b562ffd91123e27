// The operator link in the loop: the frames the HAL's transport holds are
// collected before the step's measured window and decoded inside it, so the
// board's step cost (CST) includes the safety layer's decoding, not the
// transport's work; the cycle's return frame goes out after its telemetry.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cycle/controller.hpp"
#include "core/link/operator_link.hpp"

namespace firmware {

// One cycle's received frames, as the transport gave them.
struct ReceivedFrames {
  std::uint8_t bytes[core::link::kMaxFramesPerCycle][core::link::kReceiveBufferBytes];
  std::size_t size[core::link::kMaxFramesPerCycle];
  std::uint32_t count;
  std::uint32_t transport_faults;  // receive calls that failed; each counts as a corrupt frame
};

// The link's configuration: the defaults, the HAL's settings, and this
// machine's ID as the destination every frame must carry.
core::link::LinkConfig OperatorLinkConfig(std::uint32_t machine_id);

// Up to kMaxFramesPerCycle frames from hal::ReceiveOperatorFrame.
void CollectOperatorFrames(ReceivedFrames& frames);

// Every collected frame through the link, then the cycle's command and link
// report into `in`.
void AcceptOperatorFrames(const ReceivedFrames& frames, std::uint64_t now_us, core::link::OperatorLink& link,
                          core::CycleInput& in);

// The cycle's return frame; a failure to send is counted, never acted on.
void SendReturnFrame(const core::TelemetryRecord& record, std::uint32_t machine_id, std::uint32_t& lost);

}  // namespace firmware
