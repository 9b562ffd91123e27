#include "tools/tables/compose_image.hpp"

#include <cmath>
#include <cstdint>

namespace tools {
namespace {

std::int32_t RoundUm(double m) { return static_cast<std::int32_t>(std::llround(m * 1e6)); }
// Measured error bounds are rounded up, never down.
std::int32_t CeilUm(double m) { return static_cast<std::int32_t>(std::ceil(m * 1e6)); }

}  // namespace

core::BinaryAngle AngleFromRadians(double rad) {
  constexpr double kTurn = 4294967296.0;
  double turns = rad / (2 * 3.14159265358979323846);
  turns -= std::floor(turns);  // [0, 1)
  const auto raw = static_cast<std::uint32_t>(static_cast<std::uint64_t>(std::llround(turns * kTurn)) & 0xFFFFFFFFu);
  return {static_cast<std::int32_t>(raw)};
}

ImageContents ComposeImage(const site::Site& site, const site::SiteMap& map, const machine::GeneratedMachine& m) {
  ImageContents c;
  c.machine_id = m.machine_id;
  c.machine_name = m.name;
  c.site_id = site.site_id;
  c.geometry = map.geometry;
  c.codes = map.codes;
  c.links = m.links;
  core::ExcavatorParams kin = m.kinematics;
  kin.base_position_um = {RoundUm(site.machine_position_m.x), RoundUm(site.machine_position_m.y),
                          RoundUm(site.machine_position_m.z)};
  kin.base_heading = AngleFromRadians(site.machine_heading_rad);
  c.kinematics = kin;
  const double k_m = site.has_suggested_k ? site.suggested_k_m : m.suggested_k_m;
  c.suggested_k_um = RoundUm(k_m);
  c.map_slack_um = CeilUm(map.worst_slack_m);
  c.sphere_beta_um = CeilUm(m.beta_max_m);
  c.bricks = map.bricks;
  c.utilities = site::UtilityCapsulesUm(site);
  return c;
}

}  // namespace tools
