// The simulated machine behind both the host HAL and the board HAL when no
// real excavator is attached: a run script's operator, the integer plant,
// and virtual time. Each backend forwards its hal:: calls here, so the same
// script and tables give bit-identical telemetry on host and target.
//
// Per cycle, in the order the controller loop calls it:
//   AdvanceCycle()   the plant moves for one period under the last setpoint
//                    (or holds after CommandSafeState); returns the time
//   ReadJoints()     the plant's encoders
//   ReadOperator()   the script's command for this cycle
//   WriteSetpoints() / CommandSafeState()
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/kinematics/excavator_params.hpp"
#include "core/status.hpp"
#include "hal/common/plant_model.hpp"
#include "hal/common/run_script.hpp"

namespace hal {

class SimulatedMachine {
 public:
  // `params` drive the plant's rate limits; pass the table image's
  // kinematics (or defaults when the image is invalid: the plant then never
  // moves, since the controller holds). Not kOk when the script is refused
  // (RunScript::Load; script().error() says why).
  [[nodiscard]] core::Status Init(const std::uint8_t* script, std::size_t script_bytes,
                                  const core::ExcavatorParams& params);

  std::uint64_t AdvanceCycle();
  // The simulated encoders never fail; the script's operator link may be
  // lost in a cycle (kFailedPrecondition, with the script's command in `out`).
  [[nodiscard]] core::Status ReadJoints(core::JointAngles& out);
  [[nodiscard]] core::Status ReadOperator(core::OperatorCommand& out) const;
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

 private:
  RunScript script_{};
  PlantModel plant_{};
  core::JointAngles setpoint_{};
  bool moving_ = false;
  bool started_ = false;
  std::uint32_t cycle_ = 0;  // index of the cycle being run
  std::uint64_t time_us_ = 0;
};

}  // namespace hal
