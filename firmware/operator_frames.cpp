#include "firmware/operator_frames.hpp"

#include "hal/hal.hpp"

namespace firmware {

core::link::LinkConfig OperatorLinkConfig(std::uint32_t machine_id) {
  core::link::LinkConfig config{};
  hal::AdjustLinkConfig(config);
  config.destination_id = machine_id;
  return config;
}

void CollectOperatorFrames(ReceivedFrames& frames) {
  frames.count = 0;
  frames.transport_faults = 0;
  for (std::uint32_t i = 0; i < core::link::kMaxFramesPerCycle; ++i) {
    std::size_t size = 0;
    const core::Status got = hal::ReceiveOperatorFrame(frames.bytes[frames.count], size);
    if (got == core::Status::kUnavailable) return;
    if (got != core::Status::kOk) {
      ++frames.transport_faults;
      continue;
    }
    frames.size[frames.count] = size < core::link::kReceiveBufferBytes ? size : core::link::kReceiveBufferBytes;
    ++frames.count;
  }
}

void AcceptOperatorFrames(const ReceivedFrames& frames, std::uint64_t now_us, core::link::OperatorLink& link,
                          core::CycleInput& in) {
  const std::uint32_t faults = frames.transport_faults < core::link::kMaxFramesPerCycle
                                   ? frames.transport_faults
                                   : core::link::kMaxFramesPerCycle;
  for (std::uint32_t i = 0; i < faults; ++i) link.TransportFault(now_us);
  const std::uint32_t count =
      frames.count < core::link::kMaxFramesPerCycle ? frames.count : core::link::kMaxFramesPerCycle;
  for (std::uint32_t i = 0; i < count; ++i) static_cast<void>(link.Receive(frames.bytes[i], frames.size[i], now_us));
  in.command = link.command();
  in.link = link.Report(now_us);
}

void SendReturnFrame(const core::TelemetryRecord& record, std::uint32_t machine_id, std::uint32_t& lost) {
  std::uint8_t bytes[core::link::kReturnFrameBytes];
  core::link::EncodeReturnFrame(core::link::MakeReturnFrame(record, machine_id), bytes);
  if (hal::SendReturnFrame(bytes) != core::Status::kOk && lost != UINT32_MAX) ++lost;
}

}  // namespace firmware
