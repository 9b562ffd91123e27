// The simulated machine behind both the host HAL and the board HAL when no
// real excavator is attached: a run script's operator, the integer plant,
// and virtual time. Each backend forwards its hal:: calls here, so the same
// script and tables give bit-identical telemetry on host and target.
//
// Per cycle, in the order the controller loop calls it:
//   AdvanceCycle()   the plant moves for one period under the last setpoint
//                    (or holds after CommandSafeState); returns the time
//   ReadJoints()     the plant's encoders
//   ReceiveOperatorFrame()  the script's frame for this cycle, once
//                    (hal/common/scripted_operator.hpp)
//   WriteSetpoints() / CommandSafeState()
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/kinematics/excavator_params.hpp"
#include "core/status.hpp"
#include "hal/common/plant_model.hpp"
#include "core/link/operator_link.hpp"
#include "hal/common/run_script.hpp"
#include "hal/common/scripted_operator.hpp"

namespace hal {

class SimulatedMachine {
 public:
  // `params` drive the plant's rate limits; pass the table image's
  // kinematics (or defaults when the image is invalid: the plant then never
  // moves, since the controller holds). The script's operator addresses
  // `machine_id`. Not kOk when the script is refused (RunScript::Load;
  // script().error() says why).
  [[nodiscard]] core::Status Init(const std::uint8_t* script, std::size_t script_bytes,
                                  const core::ExcavatorParams& params, std::uint32_t machine_id);

  std::uint64_t AdvanceCycle();
  // The simulated encoders never fail.
  [[nodiscard]] core::Status ReadJoints(core::JointAngles& out);
  // The script's frame of this cycle, then kUnavailable (also in a cycle
  // whose frame the script loses, and always in a live run: byte 76).
  [[nodiscard]] core::Status ReceiveOperatorFrame(std::uint8_t (&buffer)[core::link::kReceiveBufferBytes],
                                                  std::size_t& size);
  void WriteSetpoints(const core::JointAngles& setpoints);
  void CommandSafeState();
  // True while another cycle of the script remains to be run.
  bool KeepRunning() const {
    const std::uint32_t next = started_ ? cycle_ + 1 : 0;
    return next < script_.settings().cycle_count;
  }

  const RunScript& script() const { return script_; }
  const PlantModel& plant() const { return plant_; }
  std::uint32_t cycle() const { return cycle_; }
  std::uint64_t time_us() const { return time_us_; }

 private:
  RunScript script_{};
  ScriptedOperator operator_{};
  bool frame_taken_ = false;  // this cycle's frame was received
  PlantModel plant_{};
  core::JointAngles setpoint_{};
  bool moving_ = false;
  bool started_ = false;
  std::uint32_t cycle_ = 0;  // index of the cycle being run
  std::uint64_t time_us_ = 0;
};

}  // namespace hal
