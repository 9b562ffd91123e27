#include "core/clearance/clearance.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {

void EvaluateClearance(const VoxelMapView& map, const ManipulatorModel& model, const PoseUm* poses,
                       ClearanceReport& out, WorkCounter& work) {
  out.manipulator_um = fx::kInt32Max;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) out.link_um[l] = fx::kInt32Max;
  const std::uint32_t links = model.link_count < kMaxLinks ? model.link_count : kMaxLinks;
  for (std::uint32_t l = 0; l < links; ++l) {
    const LinkModel& link = model.links[l];
    std::int32_t link_min = fx::kInt32Max;
    for (std::uint32_t s = 0; s < link.sphere_count; ++s) {  // bounded by the table, checked at load
      const SphereUm& sphere = link.spheres[s];
      const Vec3Um c = Apply(poses[l], sphere.centre_um);
      link_min = fx::Min(link_min, SphereClearanceUm(map, c, sphere.radius_um, work));
    }
    out.link_um[l] = link_min;
    out.manipulator_um = fx::Min(out.manipulator_um, link_min);
  }
}

void EvaluateSphereClearances(const VoxelMapView& map, const ManipulatorModel& model, const PoseUm* poses,
                              std::int32_t* out_um, std::uint32_t out_capacity, WorkCounter& work) {
  std::uint32_t n = 0;
  const std::uint32_t links = model.link_count < kMaxLinks ? model.link_count : kMaxLinks;
  for (std::uint32_t l = 0; l < links; ++l) {
    const LinkModel& link = model.links[l];
    for (std::uint32_t s = 0; s < link.sphere_count && n < out_capacity; ++s, ++n) {
      const Vec3Um c = Apply(poses[l], link.spheres[s].centre_um);
      out_um[n] = SphereClearanceUm(map, c, link.spheres[s].radius_um, work);
    }
  }
}

}  // namespace core
