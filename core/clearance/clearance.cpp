#include "core/clearance/clearance.hpp"

#include <bit>

#include "core/clearance/fast_path.hpp"
#include "core/fixed/fixed_math.hpp"

namespace core {

std::int32_t EvaluateLinkClearance(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose,
                                   WorkCounter& work) {
  return LinkEntry<kWideHost>(map, link, pose, work);
}

std::int32_t EvaluateLinkClearance(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose,
                                   WorkCounter& work, SphereMarks& marks) {
  return LinkEntry<kWideHost>(map, link, pose, work, marks);
}

void EvaluateClearance(const VoxelMapView& map, const ManipulatorModel& model, const PoseUm* poses,
                       ClearanceReport& out, WorkCounter& work) {
  out.manipulator_um = fx::kInt32Max;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) out.link_um[l] = fx::kInt32Max;
  out.self_um = fx::kInt32Max;  // no self pairs on the plain pass (ClearanceEvaluator has them)
  out.self_pair = 0xFF;
  out.utility_um = fx::kInt32Max;  // nor utilities
  out.utility_capsule = 0xFF;
  const std::uint32_t links = model.LinkCount();
  for (std::uint32_t l = 0; l < links; ++l) {
    const std::int32_t link_min =
        LinkClearance<kWideHost>(map, model.links[l], poses[l], work, [](std::uint32_t, std::int32_t) {});
    out.link_um[l] = link_min;
    out.manipulator_um = fx::Min(out.manipulator_um, link_min);
  }
}

void EvaluateSphereClearances(const VoxelMapView& map, const ManipulatorModel& model, const PoseUm* poses,
                              std::int32_t* out_um, std::uint32_t out_capacity, WorkCounter& work) {
  std::uint32_t n = 0;
  const std::uint32_t links = model.LinkCount();
  for (std::uint32_t l = 0; l < links && n < out_capacity; ++l) {
    LinkModel link = model.links[l];
    // Only as many spheres as fit: the rest are neither evaluated nor read.
    if (link.sphere_count > out_capacity - n) link.sphere_count = out_capacity - n;
    LinkClearance<kWideHost>(map, link, poses[l], work, [&](std::uint32_t s, std::int32_t c) { out_um[n + s] = c; });
    n += link.sphere_count;
  }
}

namespace {

// The marked spheres of a link in order, each placed by locate(centre, v):
// one loop per form, so that each keeps its own constants in registers. The
// count is a local: the stores to `out` could alias `located`.
template <typename Locate>
Status ForMarkedSpheres(const LinkModel& link, const std::uint32_t* bits, VoxelIndex* out, std::uint32_t capacity,
                        std::uint32_t& located, Locate locate) {
  const SphereUm* const spheres = link.spheres;
  const std::uint32_t count = link.sphere_count;
  std::uint32_t n = 0;
  Status status = Status::kOk;
  // The marked spheres only, in order: a slide marks a few of the bucket's.
  const std::uint32_t words = (count + 31) / 32;  // bounded by the table, checked at load
  for (std::uint32_t w = 0; w < words && status == Status::kOk; ++w) {
    for (std::uint32_t left = bits[w]; left != 0; left &= left - 1) {  // at most 32 steps
      const std::uint32_t s = w * 32 + static_cast<std::uint32_t>(std::countr_zero(left));
      if (s >= count) break;
      if (n >= capacity) {
        status = Status::kResourceExhausted;
        break;
      }
      VoxelIndex v{};
      if (!locate(spheres[s].centre_um, v)) {
        status = Status::kOutOfRange;
        break;
      }
      out[n++] = v;
    }
  }
  located = n;
  return status;
}

}  // namespace

Status LocateMarkedSpheres(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose,
                           const std::uint32_t* bits, VoxelIndex* out, std::uint32_t capacity, std::uint32_t& located) {
  const FastLink f = PrepareLink(map, pose);
  const Reciprocal inv = MakeReciprocal<kWideHost>(map.geometry());
  if (!f.usable || !inv.usable) {
    return ForMarkedSpheres(link, bits, out, capacity, located,
                            [&](const Vec3Um& c, VoxelIndex& v) { return map.Locate(Apply(pose, c), v); });
  }
  const VoxelGridGeometry& g = map.geometry();
  if constexpr (kWideHost) {  // V against its bounds, as VoxelOf (fast_path.hpp)
    const std::uint32_t rho = static_cast<std::uint32_t>(g.voxel_um);
    const std::uint64_t lx = OffsetLimit(g.nx, rho), ly = OffsetLimit(g.ny, rho), lz = OffsetLimit(g.nz, rho);
    return ForMarkedSpheres(link, bits, out, capacity, located, [&f, &inv, lx, ly, lz](const Vec3Um& c, VoxelIndex& v) {
      const std::uint64_t vx = AxisSum<kWideHost>(f.r[0], f.k[0], c.x, c.y, c.z);
      const std::uint64_t vy = AxisSum<kWideHost>(f.r[1], f.k[1], c.x, c.y, c.z);
      const std::uint64_t vz = AxisSum<kWideHost>(f.r[2], f.k[2], c.x, c.y, c.z);
      if (vx >= lx || vy >= ly || vz >= lz) return false;
      v = {VoxelIndex32<kWideHost>(inv, Offset32<kWideHost>(vx)), VoxelIndex32<kWideHost>(inv, Offset32<kWideHost>(vy)),
           VoxelIndex32<kWideHost>(inv, Offset32<kWideHost>(vz))};
      return true;
    });
  }
  const std::uint32_t nx = g.nx, ny = g.ny, nz = g.nz;
  return ForMarkedSpheres(link, bits, out, capacity, located, [&f, &inv, nx, ny, nz](const Vec3Um& c, VoxelIndex& v) {
    const std::uint64_t vx = AxisSum<kWideHost>(f.r[0], f.k[0], c.x, c.y, c.z);
    const std::uint64_t vy = AxisSum<kWideHost>(f.r[1], f.k[1], c.x, c.y, c.z);
    const std::uint64_t vz = AxisSum<kWideHost>(f.r[2], f.k[2], c.x, c.y, c.z);
    if (!OffsetsFit32(vx, vy, vz)) return false;
    v = {VoxelIndex32<kWideHost>(inv, Offset32<kWideHost>(vx)), VoxelIndex32<kWideHost>(inv, Offset32<kWideHost>(vy)),
         VoxelIndex32<kWideHost>(inv, Offset32<kWideHost>(vz))};
    return v.i < nx && v.j < ny && v.k < nz;
  });
}

}  // namespace core
