#include "tools/common/synthetic_excavator.hpp"

#include <cmath>
#include <cstdint>

#include "core/fixed/angle.hpp"

namespace tools {
namespace {

std::int32_t Um(double m) { return static_cast<std::int32_t>(std::lround(m * 1e6)); }
core::BinaryAngle Deg(double d) {
  return core::AngleFromMillidegrees(static_cast<std::int32_t>(std::lround(d * 1000)));
}

}  // namespace

core::ExcavatorParams SyntheticExcavatorParams() {
  core::ExcavatorParams p{};
  p.base_position_um = {0, 0, 0};
  p.base_heading = {0};
  p.swing_height_um = Um(1.2);
  p.boom_foot_x_um = Um(0.4);
  p.boom_foot_z_um = Um(0.9);
  p.boom_length_um = Um(5.7);
  p.stick_length_um = Um(2.9);
  p.bucket_length_um = Um(1.5);
  const double mins[4] = {-180, -40, -160, -170};
  const double maxs[4] = {179.99, 70, -30, 40};
  const double rates[4] = {60, 30, 40, 60};
  for (int j = 0; j < 4; ++j) {
    p.joint_min[j] = Deg(mins[j]);
    p.joint_max[j] = Deg(maxs[j]);
    p.joint_rate_max_per_s[j] = Deg(rates[j]);
  }
  return p;
}

core::ExcavatorParams BoardTestExcavatorParams() {
  core::ExcavatorParams p = SyntheticExcavatorParams();
  p.swing_height_um = Um(1.0);
  p.boom_foot_x_um = Um(0.2);
  p.boom_foot_z_um = Um(0.8);
  const std::int32_t min_mdeg[4] = {-170000, -60000, -160000, -90000};
  const std::int32_t max_mdeg[4] = {170000, 70000, -20000, 150000};
  const std::int32_t rate_mdeg[4] = {30000, 25000, 30000, 40000};
  for (int j = 0; j < 4; ++j) {
    p.joint_min[j] = core::AngleFromMillidegrees(min_mdeg[j]);
    p.joint_max[j] = core::AngleFromMillidegrees(max_mdeg[j]);
    p.joint_rate_max_per_s[j] = core::AngleFromMillidegrees(rate_mdeg[j]);
  }
  return p;
}

}  // namespace tools
