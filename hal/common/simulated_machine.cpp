#include "hal/common/simulated_machine.hpp"

namespace hal {

core::Status SimulatedMachine::Init(const std::uint8_t* script, std::size_t script_bytes,
                                    const core::ExcavatorParams& params, std::uint32_t machine_id) {
  const core::Status loaded = script_.Load(script, script_bytes);
  if (loaded != core::Status::kOk) return loaded;
  operator_.Start(script_.settings(), machine_id);
  frame_taken_ = false;
  plant_.Init(params, script_.settings().plant, script_.settings().initial_joints);
  setpoint_ = script_.settings().initial_joints;
  moving_ = false;
  started_ = false;
  cycle_ = 0;
  time_us_ = 0;
  return core::Status::kOk;
}

std::uint64_t SimulatedMachine::AdvanceCycle() {
  if (started_) {
    plant_.Step(setpoint_, moving_, script_.settings().period_us, cycle_ + 1);
    ++cycle_;
    time_us_ += script_.settings().period_us;
  }
  frame_taken_ = false;
  started_ = true;
  return time_us_;
}

core::Status SimulatedMachine::ReadJoints(core::JointAngles& out) {
  out = plant_.Measure(cycle_);
  return core::Status::kOk;
}

core::Status SimulatedMachine::ReceiveOperatorFrame(std::uint8_t (&buffer)[core::link::kReceiveBufferBytes],
                                                    std::size_t& size) {
  size = 0;
  // A live run's frames come from the backend's transport, never the script.
  if (frame_taken_ || script_.settings().link.source != RunOperatorSource::kScript) return core::Status::kUnavailable;
  frame_taken_ = true;
  std::uint8_t frame[core::link::kCommandFrameBytes];
  if (!operator_.FrameOf(script_, cycle_, time_us_, frame)) return core::Status::kUnavailable;
  for (std::size_t i = 0; i < core::link::kCommandFrameBytes; ++i) buffer[i] = frame[i];
  size = core::link::kCommandFrameBytes;
  return core::Status::kOk;
}

void SimulatedMachine::WriteSetpoints(const core::JointAngles& setpoints) {
  setpoint_ = setpoints;
  moving_ = true;
}

void SimulatedMachine::CommandSafeState() { moving_ = false; }

}  // namespace hal
