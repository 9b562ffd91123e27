// A compiled scenario ("run script"): the operator's per-cycle commands plus
// the run's settings, in a binary form that both the host HAL and the board
// HAL replay. The host's scenario compiler (tools/sim) turns a JSON scenario,
// including its seeded random operator errors, into this; the boards embed it.
//
// Layout, little-endian:
//   0   4  magic "SSRS" (0x53525353)
//   4   2  version (1);  6: 2 bytes 0
//   8   4  cycle count N
//   12  4  period µs
//   16  16 initial joints (4 x i32 binary angle)
//   32  4  plant lag time constant µs
//   36  4  encoder LSB (binary-angle counts)
//   40  4  sensor noise amplitude (counts)
//   44  4  noise seed
//   48  4  k µm (0: use the table image's suggestion)
//   52  4  expected machine id (0: any)
//   56  1  slide rule (RunSlideRule)
//   57  1  injected plant fault: bits 0-3 kind (PlantFaultKind, 0: none), bits 4-5
//          joint (swing, boom, stick, bucket), bits 6-7 zero
//   58  3  the fault's first cycle (u24)
//   61  3  the fault's magnitude (i24, units of 256 binary-angle counts): the jump,
//          or the drift per cycle; 0 for the other kinds
//   64  N * 9 commands: reach, swing, lift, curl (i16), flags (u8: bit0 acknowledge,
//        bit1 operator link lost)
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cycle/controller_config.hpp"
#include "core/cycle/cycle_types.hpp"
#include "core/status.hpp"
#include "hal/common/plant_model.hpp"
#include "hal/common/text_line.hpp"

namespace hal {

inline constexpr std::uint32_t kRunScriptMagic = 0x53525353u;
inline constexpr std::uint16_t kRunScriptVersion = 1;
inline constexpr std::size_t kRunScriptHeaderBytes = 64;
inline constexpr std::size_t kRunScriptCommandBytes = 9;

struct RunSettings {
  std::uint32_t cycle_count;
  std::uint32_t period_us;
  core::JointAngles initial_joints;
  PlantConfig plant;
  std::int32_t k_um;
  std::uint32_t machine_id;
  std::uint8_t slide_rule;  // RunSlideRule: which slide the bucket uses
};

// Byte 56 of the header. kDefault keeps the controller's default rule.
enum class RunSlideRule : std::uint8_t { kDefault = 0, kPaperMask = 1, kMaskThenTangent = 2 };

// The script's choices applied to a controller configuration: the same on
// the host and on the boards, so both run one configuration. A script k > 0
// becomes the requested k (config.k_um); 0 leaves config.k_um as it was, and
// core::ApplyClearanceK then decides from the image's suggestion.
void ApplyRunSettings(const RunSettings& rs, core::ControllerConfig& config);

class RunScript {
 public:
  // Not kOk when the bytes are not a valid script: every header field and
  // every command is bounded (docs/scenario-format.md, "The run script").
  // kDataLoss: too short; kInvalidArgument: not a run script;
  // kUnimplemented: another version; kOutOfRange: a field, a reserved byte
  // or a command outside its range. error() then names the field, its byte
  // and the expected range.
  [[nodiscard]] core::Status Load(const std::uint8_t* data, std::size_t size);
  // Why the last Load failed; "" after one that succeeded (or none).
  const char* error() const { return error_.c_str(); }
  const RunSettings& settings() const { return settings_; }
  // The command of cycle i (i < cycle_count); returns false if the operator
  // link is lost in that cycle.
  bool CommandAt(std::uint32_t cycle, core::OperatorCommand& out) const;

 private:
  RunSettings settings_{};
  const std::uint8_t* commands_ = nullptr;
  TextLine error_;  // a copy, so that a copied script keeps its reason
};

}  // namespace hal
