#include "hal/common/run_script.hpp"

#include "core/clearance/self_clearance.hpp"
#include "core/tables/image_format.hpp"

namespace hal {

using core::image::ReadI32;
using core::image::ReadU16;
using core::image::ReadU32;

namespace {

// Bytes 57..63: one injected plant fault (kind, joint, first cycle,
// magnitude). Null when in range, else the reason.
const char* LoadPlantFault(const std::uint8_t* data, PlantFault& fault) {
  const std::uint8_t kind = data[57] & 0x0F;
  fault.kind = static_cast<PlantFaultKind>(kind);
  fault.joint = static_cast<std::uint8_t>((data[57] >> 4) & 0x03);
  fault.from_cycle = std::uint32_t{data[58]} | std::uint32_t{data[59]} << 8 | std::uint32_t{data[60]} << 16;
  // Sign-extend the 24-bit magnitude, then scale by 256: exactly the i32 range.
  const std::uint32_t raw = std::uint32_t{data[61]} | std::uint32_t{data[62]} << 8 | std::uint32_t{data[63]} << 16;
  fault.magnitude = static_cast<std::int32_t>(raw << 8);
  if (kind > kPlantFaultKindMax || (data[57] & 0xC0) != 0) {
    return "run script plant fault (byte 57) out of range: expected kind 0..4 in bits 0-3, bits 6-7 zero";
  }
  if (fault.kind == PlantFaultKind::kNone && (data[57] != 0 || fault.from_cycle != 0 || fault.magnitude != 0)) {
    return "run script bytes 57..63 must be 0 when no plant fault is injected";
  }
  return nullptr;
}

}  // namespace

namespace {

constexpr std::uint32_t kMaxRunCycles = 10000000;   // what the scenario compiler writes at most
constexpr std::uint32_t kMaxPlantLagUs = 10000000;  // 10 s
constexpr std::int32_t kMaxEncoderLsb = 1 << 24;    // an 8-bit encoder
constexpr std::int32_t kMaxNoiseCounts = 59652324;  // 5° as a binary angle, rounded up
constexpr unsigned kUnknownFlagBits = 0xE0u;        // bits 5-7: above acknowledge, link lost and link fault

bool PowerOfTwo(std::int32_t v) { return v > 0 && (v & (v - 1)) == 0; }

// Bytes 64..79, the operator link and its source (null: all in range).
const char* LinkSettingsError(const std::uint8_t* data, const RunSettings& s) {
  const RunLinkSettings& l = s.link;
  if (l.station_id == 0) return "run script operator station ID (byte 64) is 0: expected a nonzero ID";
  const std::uint32_t timeout_us = l.timeout_us != 0 ? l.timeout_us : core::link::kDefaultTimeoutUs;
  if (timeout_us < kMinLinkTimeoutUs || timeout_us > kMaxLinkTimeoutUs) {
    return "run script link timeout (byte 68) out of range: expected 0 (200 ms) or 20 ms .. 5 s";
  }
  if (timeout_us < 2 * std::uint64_t{s.period_us}) {
    return "run script link timeout (byte 68) shorter than two periods: one late frame would stop the machine";
  }
  if (l.max_delay_us != 0 && (l.max_delay_us < kMinLinkDelayUs || l.max_delay_us > timeout_us)) {
    return "run script link delay (byte 72) out of range: expected 0 (50 ms) or 1 ms .. the link timeout";
  }
  if (data[76] > static_cast<std::uint8_t>(RunOperatorSource::kLive)) {
    return "run script operator source (byte 76) out of range: expected 0 (the script's operator) or 1 (live frames)";
  }
  if ((data[77] & 0xFEU) != 0)
    return "run script filter flags (byte 77) use bits 1..7: expected only bit 0 (curl in contact)";
  if ((ReadU32(data + 76) >> 16) != 0) return "run script bytes 78..79 (reserved) are not 0";
  return nullptr;
}

// Bytes 80..95, the filter's extensions (null: all in range).
const char* FilterSettingsError(const RunSettings& s) {
  if (s.approach_band_um < 0 || s.approach_band_um > core::kMaxApproachBandUm) {
    return "run script approach band (byte 80) out of range: expected 0 (off) .. 2 m";
  }
  if ((s.self_collision_pairs >> core::kMaxLinkPairs) != 0) {
    return "run script self-collision pairs (byte 84) use bits 28..31: expected a mask of the 28 link pairs a < b "
           "(bit LinkPairIndex(a, b), core/clearance/self_clearance.hpp)";
  }
  if (s.warning_band_um < 0 || s.warning_band_um > core::kMaxWarningBandUm) {
    return "run script warning band (byte 88) out of range: expected 0 (no warning zone) .. 2 m (2000000 um)";
  }
  if (s.cycle_work_budget > kMaxRunWorkBudget) {
    return "run script cycle work budget (byte 92) out of range: expected 0 (the default) .. 100000000 work units";
  }
  return nullptr;
}

// The header's numbers against their documented ranges (null: all in range).
const char* SettingsError(const std::uint8_t* data, const RunSettings& s) {
  if (ReadU16(data + 6) != 0) return "run script bytes 6..7 (reserved) are not 0";
  if (s.cycle_count == 0 || s.cycle_count > kMaxRunCycles) {
    return "run script cycle count (byte 8) out of range: expected 1 .. 10000000";
  }
  if (s.period_us < core::kMinPeriodUs || s.period_us > core::kMaxPeriodUs) {
    return "run script period (byte 12) out of range: expected 20 us .. 1 s";
  }
  if (s.plant.lag_time_constant_us > kMaxPlantLagUs) {
    return "run script plant lag (byte 32) out of range: expected 0 .. 10 s";
  }
  if (s.plant.encoder_lsb != 0 && !(PowerOfTwo(s.plant.encoder_lsb) && s.plant.encoder_lsb <= kMaxEncoderLsb)) {
    return "run script encoder LSB (byte 36) out of range: expected 0 (ideal) or a power of two 1 .. 2^24";
  }
  if (s.plant.noise_amplitude < 0 || s.plant.noise_amplitude > kMaxNoiseCounts) {
    return "run script sensor noise (byte 40) out of range: expected 0 .. 59652324 counts (5 deg)";
  }
  if (s.k_um != 0 && (s.k_um < core::kMinKUm || s.k_um > core::kMaxKUm)) {
    return "run script k (byte 48) out of range: expected 0 (the image's suggestion) or 1 mm .. 5 m";
  }
  if (s.slide_rule > static_cast<std::uint8_t>(RunSlideRule::kMaskThenTangent)) {
    return "run script slide rule (byte 56) out of range: expected 0 (default), 1 (paper) or 2 (tangent)";
  }
  if (const char* link = LinkSettingsError(data, s)) return link;
  return FilterSettingsError(s);
}

}  // namespace

core::Status RunScript::Load(const std::uint8_t* data, std::size_t size) {
  error_ = TextLine();
  const auto refuse = [this](core::Status status, const char* reason) {
    error_ = TextLine().Text(reason);
    return status;
  };
  if (data == nullptr || size < kRunScriptHeaderBytes) {
    return refuse(core::Status::kDataLoss, "run script truncated: shorter than its header");
  }
  if (ReadU32(data) != kRunScriptMagic) return refuse(core::Status::kInvalidArgument, "not a run script (bad magic)");
  if (ReadU16(data + 4) != kRunScriptVersion) {
    return refuse(core::Status::kUnimplemented,
                  "unsupported run script version: this build reads version 3 (compile the scenario again)");
  }
  RunSettings s{};
  s.cycle_count = ReadU32(data + 8);
  s.period_us = ReadU32(data + 12);
  for (std::size_t j = 0; j < core::kJointCount; ++j) s.initial_joints.q[j] = {ReadI32(data + 16 + 4 * j)};
  s.plant.lag_time_constant_us = ReadU32(data + 32);
  s.plant.encoder_lsb = ReadI32(data + 36);
  s.plant.noise_amplitude = ReadI32(data + 40);
  s.plant.noise_seed = ReadU32(data + 44);
  s.k_um = ReadI32(data + 48);
  s.machine_id = ReadU32(data + 52);
  s.slide_rule = data[56];
  s.link = {ReadU32(data + 64), ReadU32(data + 68), ReadU32(data + 72), static_cast<RunOperatorSource>(data[76])};
  s.approach_band_um = ReadI32(data + 80);
  const std::uint32_t warning_band_um = ReadU32(data + 88);  // -1 beyond 2 m: refused by FilterSettingsError
  s.warning_band_um =
      warning_band_um <= std::uint32_t{core::kMaxWarningBandUm} ? static_cast<std::int32_t>(warning_band_um) : -1;
  s.self_collision_pairs = ReadU32(data + 84);
  s.cycle_work_budget = ReadU32(data + 92);
  s.curl_in_contact = (data[77] & 1U) != 0;
  if (const char* reason = LoadPlantFault(data, s.plant.fault)) return refuse(core::Status::kOutOfRange, reason);
  if (const char* reason = SettingsError(data, s)) return refuse(core::Status::kOutOfRange, reason);
  if ((size - kRunScriptHeaderBytes) / kRunScriptCommandBytes < s.cycle_count) {
    return refuse(core::Status::kDataLoss, "run script truncated: fewer commands than its cycle count");
  }
  // Every command: the controller never sees a deflection beyond full stick
  // or a flag it does not know from a script (bounded by the cycle count).
  static constexpr const char* kAxes[4] = {"reach", "swing", "lift", "curl"};
  for (std::uint32_t i = 0; i < s.cycle_count; ++i) {
    const std::size_t at = kRunScriptHeaderBytes + std::size_t{i} * kRunScriptCommandBytes;
    for (std::size_t a = 0; a < 4; ++a) {
      const auto v = static_cast<std::int16_t>(ReadU16(data + at + 2 * a));
      if (v < -core::kStickFull || v > core::kStickFull) {
        error_ = TextLine().Text("run script command of cycle ").Dec(i).Text(" (byte ").Dec(at + 2 * a).Text("): ");
        error_.Text(kAxes[a]).Text(" ").Dec(v).Text(" outside -1000 .. 1000");
        return core::Status::kOutOfRange;
      }
    }
    if ((data[at + 8] & kUnknownFlagBits) != 0u) {
      error_ = TextLine().Text("run script command of cycle ").Dec(i).Text(" (byte ").Dec(at + 8).Text("): ");
      error_.Text("flags use bits 5-7: expected 0 (bit 0 acknowledge, 1 link lost, 2-4 link fault)");
      return core::Status::kOutOfRange;
    }
  }
  settings_ = s;
  commands_ = data + kRunScriptHeaderBytes;
  return core::Status::kOk;
}

void ApplyRunSettings(const RunSettings& rs, core::ControllerConfig& config) {
  config.period_us = rs.period_us;
  config.approach_band_um = rs.approach_band_um;
  config.warning_band_um = rs.warning_band_um;
  config.self_collision_pairs = rs.self_collision_pairs;
  config.cycle_work_budget = rs.cycle_work_budget;
  config.curl_in_contact = rs.curl_in_contact;
  if (rs.k_um > 0) config.k_um = rs.k_um;
  if (rs.slide_rule == static_cast<std::uint8_t>(RunSlideRule::kPaperMask)) config.slide = core::SlideRule::kPaperMask;
  if (rs.slide_rule == static_cast<std::uint8_t>(RunSlideRule::kMaskThenTangent)) {
    config.slide = core::SlideRule::kMaskThenTangent;
  }
  // The sensor checks take the simulated plant's encoder and lag as the
  // machine's data sheet: a noisier encoder or a slower plant than the
  // defaults assume widens their bounds (never narrows them).
  const std::int64_t noise = std::int64_t{rs.plant.noise_amplitude > 0 ? rs.plant.noise_amplitude : 0} +
                             (rs.plant.encoder_lsb > 1 ? rs.plant.encoder_lsb : 1);
  if (noise > config.sensor.sensor_noise.raw) {
    config.sensor.sensor_noise = {
        static_cast<std::int32_t>(noise < core::kMaxSensorNoise ? noise : core::kMaxSensorNoise)};
  }
  if (rs.plant.lag_time_constant_us > config.sensor.plant_lag_bound_us) {
    config.sensor.plant_lag_bound_us = rs.plant.lag_time_constant_us < core::kMaxPlantLagBoundUs
                                           ? rs.plant.lag_time_constant_us
                                           : core::kMaxPlantLagBoundUs;
  }
}

void ApplyRunLinkSettings(const RunSettings& rs, core::link::LinkConfig& config) {
  config.source_id = rs.link.station_id;
  if (rs.link.timeout_us != 0) config.timeout_us = rs.link.timeout_us;
  if (rs.link.max_delay_us != 0) config.max_delay_us = rs.link.max_delay_us;
}

bool RunScript::CommandAt(std::uint32_t cycle, ScriptedCommand& out) const {
  out = ScriptedCommand{};
  if (commands_ == nullptr || cycle >= settings_.cycle_count) return false;
  const std::uint8_t* c = commands_ + std::size_t{cycle} * kRunScriptCommandBytes;
  out.command.reach = static_cast<std::int16_t>(ReadU16(c));
  out.command.swing = static_cast<std::int16_t>(ReadU16(c + 2));
  out.command.lift = static_cast<std::int16_t>(ReadU16(c + 4));
  out.command.curl = static_cast<std::int16_t>(ReadU16(c + 6));
  out.command.acknowledge = (c[8] & 1) != 0;
  out.link_lost = (c[8] & 2) != 0;
  out.link_fault = static_cast<ScriptLinkFault>((c[8] >> 2) & 7u);  // all 8 values are faults (kScriptLinkFaultMax)
  return true;
}

}  // namespace hal
