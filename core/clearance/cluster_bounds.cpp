#include "core/clearance/cluster_bounds.hpp"

#include "core/clearance/culled_path.hpp"
#include "core/fixed/fixed_math.hpp"

namespace core {

// One cluster's bound (cluster_bounds.hpp): the centre is the middle of the
// members' box, clamped to the members' centres so it is an int32; false if
// the members are too far apart for the 64-bit norm or the bound too large.
bool BoundSphereSet(const SphereUm* members, std::uint32_t count, SphereUm& out) {
  if (count == 0) return false;
  // count >= 1: start from member 0.
  const std::int64_t c0[3] = {members[0].centre_um.x, members[0].centre_um.y, members[0].centre_um.z};
  std::int64_t lo[3] = {c0[0], c0[1], c0[2]}, hi[3] = {c0[0], c0[1], c0[2]};
  std::int64_t cmin[3] = {c0[0], c0[1], c0[2]}, cmax[3] = {c0[0], c0[1], c0[2]};
  for (std::uint32_t s = 0; s < count; ++s) {  // count <= kClusterSize
    const std::int64_t c[3] = {members[s].centre_um.x, members[s].centre_um.y, members[s].centre_um.z};
    const std::int64_t r = members[s].radius_um > 0 ? members[s].radius_um : 0;
    for (int a = 0; a < 3; ++a) {
      lo[a] = c[a] - r < lo[a] ? c[a] - r : lo[a];
      hi[a] = c[a] + r > hi[a] ? c[a] + r : hi[a];
      cmin[a] = c[a] < cmin[a] ? c[a] : cmin[a];
      cmax[a] = c[a] > cmax[a] ? c[a] : cmax[a];
    }
  }
  constexpr std::int64_t kMaxApartUm = std::int64_t{1} << 30;
  std::int32_t centre[3];
  for (int a = 0; a < 3; ++a) {
    if (cmax[a] - cmin[a] > kMaxApartUm) return false;
    std::int64_t m = (lo[a] + hi[a]) >> 1;  // floor; any point is correct, the middle is tight
    m = m < cmin[a] ? cmin[a] : (m > cmax[a] ? cmax[a] : m);
    centre[a] = static_cast<std::int32_t>(m);
  }
  std::int64_t radius = 0;
  for (std::uint32_t s = 0; s < count; ++s) {
    // |diff| <= 2^30 per axis: the squares sum below 2^62.
    const std::int64_t dx = std::int64_t{members[s].centre_um.x} - centre[0];
    const std::int64_t dy = std::int64_t{members[s].centre_um.y} - centre[1];
    const std::int64_t dz = std::int64_t{members[s].centre_um.z} - centre[2];
    const std::uint64_t sq = static_cast<std::uint64_t>(dx * dx + dy * dy + dz * dz);
    const std::int64_t reach =
        std::int64_t{fx::IsqrtCeil64(sq)} + (members[s].radius_um > 0 ? members[s].radius_um : 0);
    radius = reach > radius ? reach : radius;
  }
  radius += (radius >> 20) + 3;  // the pose slack
  if (radius >= (std::int64_t{1} << 30)) return false;
  out = {{centre[0], centre[1], centre[2]}, static_cast<std::int32_t>(radius)};
  return true;
}

std::uint32_t BuildClusterBounds(const ManipulatorModel& model, ClusterBounds& out) {
  std::uint32_t used = 0;
  out.link_count = model.LinkCount();
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) {
    out.first[l] = used;
    out.count[l] = 0;
    out.spheres[l] = nullptr;
    out.sphere_count[l] = 0;
    if (l >= out.link_count) continue;
    const LinkModel& link = model.links[l];
    const std::uint32_t n = (link.sphere_count / kClusterSize) + (link.sphere_count % kClusterSize != 0 ? 1 : 0);
    if (n == 0 || link.spheres == nullptr || n > kMaxClusters - used) continue;
    bool ok = true;
    for (std::uint32_t b = 0; b < n && ok; ++b) {  // n <= kMaxClusters
      const std::uint32_t begin = b * kClusterSize;
      const std::uint32_t left = link.sphere_count - begin;
      ok = BoundSphereSet(link.spheres + begin, left < kClusterSize ? left : kClusterSize, out.bound[used + b]);
    }
    if (!ok) continue;
    out.count[l] = n;
    out.spheres[l] = link.spheres;
    out.sphere_count[l] = link.sphere_count;
    used += n;
  }
  return used;
}

std::int32_t EvaluateLinkClearanceCulled(const VoxelMapView& map, const LinkModel& link, const ClusterBounds& clusters,
                                         std::uint32_t link_index, const PoseUm& pose, std::int32_t exact_below_um,
                                         WorkCounter& work) {
  return CulledEntry<kWideHost>(map, link, clusters, link_index, pose, exact_below_um, work);
}

std::int32_t EvaluateLinkClearanceCulled(const VoxelMapView& map, const LinkModel& link, const ClusterBounds& clusters,
                                         std::uint32_t link_index, const PoseUm& pose, std::int32_t exact_below_um,
                                         WorkCounter& work, SphereMarks& marks) {
  return CulledEntry<kWideHost>(map, link, clusters, link_index, pose, exact_below_um, work, marks);
}

}  // namespace core
