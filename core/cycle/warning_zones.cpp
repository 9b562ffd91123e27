#include "core/cycle/warning_zones.hpp"

namespace core {

const char* ZoneName(Zone zone) {
  switch (zone) {
    case Zone::kClear: return "clear";
    case Zone::kWarning: return "warning";
    case Zone::kStop: return "stop";
    case Zone::kUnknown: return "unknown";
  }
  return "invalid";
}

std::uint16_t PackZones(const std::int32_t (&link_um)[kMaxLinks], std::int32_t k_um, std::int32_t warning_band_um) {
  std::uint32_t zones = 0;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) {
    zones |= static_cast<std::uint32_t>(ClassifyZone(link_um[l], k_um, warning_band_um)) << (2 * l);
  }
  return static_cast<std::uint16_t>(zones);
}

Zone WorstZone(std::uint16_t zones) {
  std::uint32_t worst = 0;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) {
    const std::uint32_t z = (zones >> (2 * l)) & 3u;
    if (z > worst) worst = z;
  }
  return static_cast<Zone>(worst);
}

}  // namespace core
