// The controller's configuration: what a run or a site may set, its
// documented ranges, and the precedence rule for k. Apart from the step's
// state so that the HAL, which adjusts a configuration, needs only this.
#pragma once

#include <cstdint>

#include "core/cycle/sensor_plausibility.hpp"
#include "core/cycle/warning_zones.hpp"
#include "core/filter/approach_band.hpp"
#include "core/filter/filter.hpp"
#include "core/fixed/angle.hpp"
#include "core/kinematics/excavator_params.hpp"
#include "core/tables/tables_view.hpp"

namespace core {

struct ControllerConfig {
  std::int32_t k_um;                        // minimum allowable clearance
  std::uint32_t period_us;                  // cycle period t_c (10 ms default)
  std::int32_t reach_speed_um_per_s;        // full stick: radial bucket speed
  std::int32_t lift_speed_um_per_s;         // full stick: vertical bucket speed
  std::int32_t swing_speed_um_per_s;        // full stick: tangential bucket speed at the bucket
  BinaryAngle curl_rate_per_s;              // full stick: bucket curl rate
  LinkMode link_mode[kExcavatorLinkCount];  // default: bucket slippery, the rest sticky
  bool use_image_modes;                     // true: take modes from the table image instead
  // No tunnelling: the most any sphere centre may move in one cycle. Must be
  // <= k, so the discrete check cannot step over an obstacle thinner than k.
  std::int32_t max_sphere_step_um;
  // Re-synchronise the reference to the measured joints when any joint lags
  // its last setpoint by more than this.
  BinaryAngle tracking_window;
  // Latch kClearanceLost when the measured configuration's clearance falls
  // below this (0: the conservative estimate says contact is possible).
  std::int32_t clearance_fault_um;
  // How the slippery bucket slides (core/filter/filter.hpp): the paper's Λ,
  // or Λ then the tangent slide for sloped stencils (the default).
  SlideRule slide;
  // Rate, stuck and tracking checks on the joint readings (kSensorFault).
  SensorPlausibilityConfig sensor;
  // Fractional λ: the band above k in which the commanded link slows
  // towards obstacles (core/filter/approach_band.hpp); 0: off.
  std::int32_t approach_band_um;
  // Warning zones (core/cycle/warning_zones.hpp): the band above k reported
  // as the warning zone; 0: stop and clear only.
  std::int32_t warning_band_um;
  // Self-collision: the link pairs whose spheres are checked against each
  // other (core/clearance/self_clearance.hpp, a mask in triangular order;
  // 0: none). Self-contact is sticky: a command that brings a pair within k
  // is stopped, whatever the links' modes.
  std::uint32_t self_collision_pairs;
  // The cycle's work budget (core/cycle/work_budget.hpp), in work units;
  // 0: kDefaultCycleWorkBudget. Raised to the tables' MinCycleWorkBudget.
  std::uint32_t cycle_work_budget;
  // Curl in slippery contact (core/filter/filter.hpp, Attitude): a curl
  // command in contact is kept when the curled bucket, its teeth slid along
  // the surface, stays at least k clear; otherwise the curl alone is
  // removed, as the paper does. false: always removed.
  bool curl_in_contact;
};

// The threshold every clearance pass of the cycle is exact below: k + w, so
// that the zones see per-sphere minima up to the warning boundary (k alone
// when w = 0, today's passes). In range for a valid configuration.
constexpr std::int32_t ZoneThresholdUm(const ControllerConfig& config) { return config.k_um + config.warning_band_um; }

// The controller's own k when neither the run nor the image gives one.
inline constexpr std::int32_t kDefaultKUm = 100000;  // 10 cm
// ControllerConfig::k_um before ApplyClearanceK: no k requested yet.
inline constexpr std::int32_t kKNotRequested = 0;

ControllerConfig DefaultControllerConfig();

// Where a run's k came from.
enum class KSource : std::uint8_t { kRequested, kImageSuggestion, kDefault };
const char* KSourceName(KSource source);

// The one precedence rule for the minimum clearance k, used by the firmware
// loop and the host HAL alike: a requested k (run script, scenario or command
// line; <= 0: none) wins, else the table image's suggestion (<= 0: none, or
// no valid image), else kDefaultKUm. Sets config.k_um and tightens the
// no-tunnelling bound to k/2 when it exceeds k, so the step never passes k.
KSource ApplyClearanceK(ControllerConfig& config, std::int32_t requested_k_um, std::int32_t image_suggested_k_um);

// The documented ranges of a ControllerConfig. With them the cycle's
// arithmetic cannot overflow: Increment's rate (an image's joint rate
// < 2^31, the curl rate <= 2^30, a speed <= 10^7) * 1000 * period stays below
// 2^31 * 1000 * 10^6 < 2^61, and a per-cycle step fits int32.
inline constexpr std::int32_t kMinKUm = image::kMinSuggestedKUm;  // any k an image may suggest
inline constexpr std::int32_t kMaxKUm = image::kMaxSuggestedKUm;
inline constexpr std::uint32_t kMinPeriodUs = 20;            // the boards' shortest period
inline constexpr std::uint32_t kMaxPeriodUs = 1000000;       // 1 s
inline constexpr std::int32_t kMaxSpeedUmPerS = 10000000;    // 10 m/s at full stick
inline constexpr std::int32_t kMaxCurlRatePerS = 1 << 30;    // 90°/s
inline constexpr std::int32_t kMaxTrackingWindow = 1 << 30;  // 90°

// Why a configuration was refused.
enum class ConfigFault : std::uint8_t {
  kNone = 0,
  kKOutOfRange,
  kPeriodOutOfRange,
  kSpeedOutOfRange,  // reach, lift or swing speed
  kCurlRateOutOfRange,
  kSphereStepOutOfRange,  // the no-tunnelling bound: 1 um .. k
  kTrackingWindowOutOfRange,
  kClearanceFaultOutOfRange,
  kBadLinkMode,
  kBadSlideRule,
  kApproachBandOutOfRange,
  kWarningBandOutOfRange,
  kSelfPairsOutOfRange,  // a self-collision pair beyond the model's links
};
inline constexpr ConfigFault kLastConfigFault = ConfigFault::kSelfPairsOutOfRange;
const char* ConfigFaultName(ConfigFault fault);

// Every field of `config` against its range; the first one out of range.
// Self pairs are checked against kMaxLinks here, against the tables' links by
// ValidateConfigForTables.
ConfigFault ValidateControllerConfig(const ControllerConfig& config);

// ValidateControllerConfig, then the self-collision pairs against the links
// the tables' model has (InitController's check, and what the firmware names).
ConfigFault ValidateConfigForTables(const ControllerConfig& config, const TablesView& tables);

}  // namespace core
