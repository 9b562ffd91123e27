#include "core/cycle/controller_config.hpp"

#include "core/clearance/self_clearance.hpp"
#include "core/kinematics/excavator_params.hpp"

namespace core {

ControllerConfig DefaultControllerConfig() {
  ControllerConfig c{};
  c.k_um = kDefaultKUm;
  c.period_us = 10000;
  c.reach_speed_um_per_s = 500000;
  c.lift_speed_um_per_s = 500000;
  c.swing_speed_um_per_s = 500000;
  c.curl_rate_per_s = AngleFromMillidegrees(30000);
  for (auto& m : c.link_mode) m = LinkMode::kSticky;
  c.link_mode[kLinkBucket] = LinkMode::kSlippery;
  c.use_image_modes = false;
  c.max_sphere_step_um = 50000;  // 5 cm: half of the default k
  c.tracking_window = AngleFromMillidegrees(1000);
  c.clearance_fault_um = 0;
  c.slide = SlideRule::kMaskThenTangent;
  c.approach_band_um = 0;      // today's behaviour unless a run asks for the band
  c.cycle_work_budget = 0;     // the default budget
  c.curl_in_contact = false;   // the paper's rule unless a run asks for it
  c.warning_band_um = 0;       // zones stop and clear only unless a run asks for the band
  c.self_collision_pairs = 0;  // no self pairs unless a run configures them
  c.sensor = DefaultSensorPlausibilityConfig();
  return c;
}

const char* KSourceName(KSource source) {
  switch (source) {
    case KSource::kRequested: return "run script";
    case KSource::kImageSuggestion: return "table image's suggestion";
    case KSource::kDefault: return "controller default";
  }
  return "unknown";
}

KSource ApplyClearanceK(ControllerConfig& config, std::int32_t requested_k_um, std::int32_t image_suggested_k_um) {
  KSource source = KSource::kDefault;
  config.k_um = kDefaultKUm;
  if (requested_k_um > 0) {
    source = KSource::kRequested;
    config.k_um = requested_k_um;
  } else if (image_suggested_k_um > 0) {
    source = KSource::kImageSuggestion;
    config.k_um = image_suggested_k_um;
  }
  if (config.max_sphere_step_um > config.k_um) config.max_sphere_step_um = config.k_um / 2;
  return source;
}

const char* ConfigFaultName(ConfigFault fault) {
  switch (fault) {
    case ConfigFault::kNone: return "none";
    case ConfigFault::kKOutOfRange: return "k_out_of_range: expected 1 mm .. 5 m";
    case ConfigFault::kPeriodOutOfRange: return "period_out_of_range: expected 20 us .. 1 s";
    case ConfigFault::kSpeedOutOfRange: return "speed_out_of_range: reach, lift and swing speeds 0 .. 10 m/s";
    case ConfigFault::kCurlRateOutOfRange: return "curl_rate_out_of_range: expected 0 .. 90 deg/s";
    case ConfigFault::kSphereStepOutOfRange: return "sphere_step_out_of_range: expected 1 um .. k (no tunnelling)";
    case ConfigFault::kTrackingWindowOutOfRange: return "tracking_window_out_of_range: expected 0 .. 90 deg";
    case ConfigFault::kClearanceFaultOutOfRange: return "clearance_fault_out_of_range: expected 0 .. k";
    case ConfigFault::kBadLinkMode: return "link_mode_invalid: expected sticky or slippery";
    case ConfigFault::kBadSlideRule: return "slide_rule_invalid: expected paper or tangent";
    case ConfigFault::kApproachBandOutOfRange: return "approach_band_out_of_range: expected 0 .. 2 m";
    case ConfigFault::kWarningBandOutOfRange: return "warning_band_out_of_range: expected 0 .. 2 m";
    case ConfigFault::kSelfPairsOutOfRange:
      return "self_collision_pairs_out_of_range: expected pairs of the table image's links only";
  }
  return "unknown";
}

ConfigFault ValidateControllerConfig(const ControllerConfig& c) {
  auto in = [](std::int64_t v, std::int64_t lo, std::int64_t hi) { return v >= lo && v <= hi; };
  if (!in(c.k_um, kMinKUm, kMaxKUm)) return ConfigFault::kKOutOfRange;
  if (!in(c.period_us, kMinPeriodUs, kMaxPeriodUs)) return ConfigFault::kPeriodOutOfRange;
  const std::int32_t speeds[3] = {c.reach_speed_um_per_s, c.lift_speed_um_per_s, c.swing_speed_um_per_s};
  for (const std::int32_t speed : speeds) {
    if (!in(speed, 0, kMaxSpeedUmPerS)) return ConfigFault::kSpeedOutOfRange;
  }
  if (!in(c.curl_rate_per_s.raw, 0, kMaxCurlRatePerS)) return ConfigFault::kCurlRateOutOfRange;
  if (!in(c.max_sphere_step_um, 1, c.k_um)) return ConfigFault::kSphereStepOutOfRange;
  if (!in(c.tracking_window.raw, 0, kMaxTrackingWindow)) return ConfigFault::kTrackingWindowOutOfRange;
  if (!in(c.clearance_fault_um, 0, c.k_um)) return ConfigFault::kClearanceFaultOutOfRange;
  for (const LinkMode mode : c.link_mode) {
    if (mode != LinkMode::kSticky && mode != LinkMode::kSlippery) return ConfigFault::kBadLinkMode;
  }
  if (c.slide != SlideRule::kPaperMask && c.slide != SlideRule::kMaskThenTangent) return ConfigFault::kBadSlideRule;
  if (!in(c.approach_band_um, 0, kMaxApproachBandUm)) return ConfigFault::kApproachBandOutOfRange;
  if (!in(c.warning_band_um, 0, kMaxWarningBandUm)) return ConfigFault::kWarningBandOutOfRange;
  if ((c.self_collision_pairs & ~SelfPairsAllowed(kMaxLinks)) != 0) return ConfigFault::kSelfPairsOutOfRange;
  return ConfigFault::kNone;
}

ConfigFault ValidateConfigForTables(const ControllerConfig& c, const TablesView& tables) {
  const ConfigFault fault = ValidateControllerConfig(c);
  if (fault != ConfigFault::kNone) return fault;
  if ((c.self_collision_pairs & ~SelfPairsAllowed(tables.model.LinkCount())) != 0) {
    return ConfigFault::kSelfPairsOutOfRange;
  }
  return ConfigFault::kNone;
}

}  // namespace core
