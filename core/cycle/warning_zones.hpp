// Warning zones: per link, three zones by its clearance v (µm), for a lamp
// or buzzer and for the incursion log (core/cycle/incursion_log.hpp):
//   stop      v <= k           (within k: the filter's minimum)
//   warning   k < v <= k + w   (within the warning band w above k)
//   clear     v > k + w
// Each boundary belongs to the more severe zone, and v never exceeds the
// true distance of the link's spheres (core/clearance/clearance.hpp), so a
// link truly within k + w of an obstacle is never reported clear, nor one
// truly within k anything but stop. With w > 0 every pass of the cycle is
// exact below k + w (ControllerConfig::ZoneThresholdUm), so there v is the
// per-sphere minimum and no culling bound widens the warning zone; w = 0
// reports only stop and clear.
#pragma once

#include <cstdint>

#include "core/model/sphere_model.hpp"

namespace core {

enum class Zone : std::uint8_t {
  kClear = 0,
  kWarning = 1,
  kStop = 2,
  kUnknown = 3,  // no clearance was computed (a boot fault: tables or configuration refused)
};

const char* ZoneName(Zone zone);

// The widest warning band the configuration takes (ValidateControllerConfig).
inline constexpr std::int32_t kMaxWarningBandUm = 2000000;  // 2 m

// The zone of one clearance. k and w within their configured ranges (k <=
// 5 m, w <= 2 m), so k + w cannot overflow; any clearance is accepted.
constexpr Zone ClassifyZone(std::int32_t clearance_um, std::int32_t k_um, std::int32_t warning_band_um) {
  if (clearance_um <= k_um) return Zone::kStop;
  if (std::int64_t{clearance_um} <= std::int64_t{k_um} + warning_band_um) return Zone::kWarning;
  return Zone::kClear;
}

// Telemetry's zone word: link l's zone in bits 2l .. 2l + 1 (kMaxLinks = 8
// links, 16 bits).
inline constexpr std::uint16_t kAllZonesUnknown = 0xFFFF;

std::uint16_t PackZones(const std::int32_t (&link_um)[kMaxLinks], std::int32_t k_um, std::int32_t warning_band_um);

constexpr Zone LinkZone(std::uint16_t zones, std::uint32_t link) {
  return link < kMaxLinks ? static_cast<Zone>((zones >> (2 * link)) & 3u) : Zone::kClear;
}

// The most severe zone of any link: what the lamp shows (unknown above stop).
Zone WorstZone(std::uint16_t zones);

}  // namespace core
