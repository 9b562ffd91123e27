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
//   64  4  the operator station's ID (the source of every command frame; not 0)
//   68  4  link timeout µs (0: the default, 200 ms; else 20 ms .. 5 s, and at least 2 periods)
//   72  4  longest acceptable frame delay µs (0: the default, 50 ms; else 1 ms .. the timeout)
//   76  1  operator source (RunOperatorSource): 0 the script's operator (its commands
//          below), 1 live frames from the backend's transport (the boards' link UART,
//          the host's OperatorTransport); the commands then only count the cycles
//   77  1  filter flags: bit 0 curl in slippery contact (core/filter/filter.hpp, Attitude);
//          bits 1-7 zero
//   78  2  reserved, 0
//   80  4  approach band µm (fractional λ, core/filter/approach_band.hpp; 0: off; <= 2 m)
//   84  4  self-collision link pairs (u32 mask, bit LinkPairIndex(a, b) for the pair a < b in
//          triangular order: (0,1) bit 0 .. (0,7) bit 6, (1,2) bit 7 .. (6,7) bit 27;
//          core/clearance/self_clearance.hpp); bits 28-31 zero; 0: none. Pairs beyond the
//          table image's links are refused when the controller starts (config_invalid)
//   88  4  warning band µm (u32; the warning zone above k, core/cycle/warning_zones.hpp;
//          0: zones stop and clear only; <= 2 m)
//   92  4  cycle work budget, work units (u32; core/cycle/work_budget.hpp; 0: the default;
//          <= 100000000; raised to the tables' minimum when smaller)
//   96  N * 9 commands: reach, swing, lift, curl (i16), flags (u8: bit 0 acknowledge,
//        bit 1 no frame sent (the link lost), bits 2-4 the frame's injected link fault
//        (ScriptLinkFault, 0: none), bits 5-7 zero)
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cycle/controller_config.hpp"
#include "core/cycle/cycle_types.hpp"
#include "core/link/link_monitor.hpp"
#include "core/status.hpp"
#include "hal/common/plant_model.hpp"
#include "hal/common/text_line.hpp"

namespace hal {

inline constexpr std::uint32_t kRunScriptMagic = 0x53525353u;
inline constexpr std::uint16_t kRunScriptVersion = 3;
inline constexpr std::size_t kRunScriptHeaderBytes = 96;
inline constexpr std::size_t kRunScriptCommandBytes = 9;

// Byte 76: where the operator's frames come from.
enum class RunOperatorSource : std::uint8_t {
  kScript = 0,  // the script's own station (hal/common/scripted_operator.hpp)
  kLive = 1,    // a live station on the backend's transport; the script sets only the run
};

// The operator link as the script's station runs it; 0 selects a default.
struct RunLinkSettings {
  std::uint32_t station_id;
  std::uint32_t timeout_us;
  std::uint32_t max_delay_us;
  RunOperatorSource source;
};

inline constexpr std::uint32_t kMinLinkTimeoutUs = 20000;
inline constexpr std::uint32_t kMaxLinkTimeoutUs = 5000000;
inline constexpr std::uint32_t kMinLinkDelayUs = 1000;

// What the script's station does to one cycle's frame (command flags bits
// 2-4), so that every error class of the link can be played. Each faulty
// frame replaces the cycle's good one (hal/common/scripted_operator.hpp).
enum class ScriptLinkFault : std::uint8_t {
  kNone = 0,
  kCorrupt,      // one bit flipped after the CRC: corruption
  kRepeat,       // the last good frame again: repetition
  kMasquerade,   // from another station (CRC valid): masquerade
  kMisaddress,   // to another machine (CRC valid): addressing
  kOldSequence,  // two sequence numbers back: wrong order
  kInsertion,    // 1000 sequence numbers ahead: insertion
  kDelayed,      // stamped twice the longest delay ago: delay
};
inline constexpr std::uint8_t kScriptLinkFaultMax = 7;

// One cycle of the script.
struct ScriptedCommand {
  core::OperatorCommand command;
  bool link_lost;  // no frame this cycle
  ScriptLinkFault link_fault;
};

struct RunSettings {
  std::uint32_t cycle_count;
  std::uint32_t period_us;
  core::JointAngles initial_joints;
  PlantConfig plant;
  std::int32_t k_um;
  std::uint32_t machine_id;
  std::uint8_t slide_rule;  // RunSlideRule: which slide the bucket uses
  RunLinkSettings link;
  std::int32_t approach_band_um;
  std::int32_t warning_band_um;        // bytes 88..91 (read as u32, bounded to 2 m)
  std::uint32_t self_collision_pairs;  // byte 84: the self-collision pair mask
  std::uint32_t cycle_work_budget;     // bytes 92..95 (0: the default)
  bool curl_in_contact;                // byte 77, bit 0
};

// The largest cycle work budget a run script may ask for: far above any
// model's worst case (MaxVoxelReadsPerCycle of 2048 spheres), so larger values
// can only be mistakes.
inline constexpr std::uint32_t kMaxRunWorkBudget = 100000000;

// Byte 56 of the header. kDefault keeps the controller's default rule.
enum class RunSlideRule : std::uint8_t { kDefault = 0, kPaperMask = 1, kMaskThenTangent = 2 };

// The script's choices applied to a controller configuration: the same on
// the host and on the boards, so both run one configuration. A script k > 0
// becomes the requested k (config.k_um); 0 leaves config.k_um as it was, and
// core::ApplyClearanceK then decides from the image's suggestion.
void ApplyRunSettings(const RunSettings& rs, core::ControllerConfig& config);
// The same for the operator link's configuration (its destination is not
// the script's to set).
void ApplyRunLinkSettings(const RunSettings& rs, core::link::LinkConfig& config);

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
  // Cycle i's command and link flags; false (and all zero) past the end.
  bool CommandAt(std::uint32_t cycle, ScriptedCommand& out) const;

 private:
  RunSettings settings_{};
  const std::uint8_t* commands_ = nullptr;
  TextLine error_;  // a copy, so that a copied script keeps its reason
};

}  // namespace hal
