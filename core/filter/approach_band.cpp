#include "core/filter/approach_band.hpp"

namespace core {
namespace {

constexpr int Sign(std::int32_t v) { return static_cast<int>(v > 0) - static_cast<int>(v < 0); }

// Per axis, one face at a time: a neighbour in the component's direction
// with a smaller code lies towards an obstacle (Λ's face test, without its
// edge and corner rules: here nothing is removed, only slowed).
LambdaMask FacesTowards(const VoxelMapView& map, const VoxelIndex& v, const Vec3Um& d, WorkCounter& work) {
  const VoxelMapView::Neighbourhood around(map, v);
  ++work.voxel_reads;
  const std::uint8_t here = around.At(0, 0, 0);
  auto lower = [&](int i, int j, int k) {
    ++work.voxel_reads;
    return around.At(i, j, k) < here;
  };
  LambdaMask m;
  if (d.x != 0 && lower(Sign(d.x), 0, 0)) m.x = false;
  if (d.y != 0 && lower(0, Sign(d.y), 0)) m.y = false;
  if (d.z != 0 && lower(0, 0, Sign(d.z))) m.z = false;
  return m;
}

// c · (d − k) / b, rounded towards zero: 0 <= (d − k) < b, so |result| < |c|.
std::int32_t Scaled(std::int32_t c, std::int64_t above_k_um, std::int64_t band_um) {
  return static_cast<std::int32_t>(std::int64_t{c} * above_k_um / band_um);
}

}  // namespace

ApproachResult SlowTowardsObstacles(ClearanceEvaluator& clearance, const PoseUm* current, const Vec3Um& command_um,
                                    const FilterSettings& settings, std::int32_t band_um, FilterWorkspace& ws,
                                    WorkCounter& work) {
  ApproachResult r{command_um, kApproachScaleFull, LambdaMask{}};
  const std::uint32_t l = settings.commanded_link;
  if (band_um <= 0 || band_um > kMaxApproachBandUm || IsZero(command_um) || l >= clearance.model().LinkCount()) {
    return r;
  }
  // k + b <= 5 m + 2 m: no overflow. Below it the link's value is exact, and
  // the spheres within it are marked.
  const std::int32_t top_um = settings.k_um + band_um;
  for (auto& word : ws.contact_bits) word = 0;
  SphereMarks marks{top_um, ws.contact_bits, 0};
  const std::int32_t d_um = clearance.Link(l, current[l], top_um, work, marks);
  if (work.stopped || d_um >= top_um || d_um < settings.k_um) return r;
  std::uint32_t located = 0;
  const bool inside =
      clearance.LocateContacts(l, current[l], ws.contact_bits, ws.contact_voxels, kMaxSpheres, located) == Status::kOk;
  // A sphere outside the map: no direction is known to be clear, so every
  // component slows.
  LambdaMask towards = inside ? LambdaMask{} : LambdaMask{false, false, false};
  ForNeighbourhoods(work, inside ? located : 0, 4, [&](std::uint32_t c) {
    towards = And(towards, FacesTowards(clearance.map(), ws.contact_voxels[c], command_um, work));
  });
  const std::int64_t above_k_um = std::int64_t{d_um} - settings.k_um;
  r.towards = towards;
  r.command_um = {towards.x ? command_um.x : Scaled(command_um.x, above_k_um, band_um),
                  towards.y ? command_um.y : Scaled(command_um.y, above_k_um, band_um),
                  towards.z ? command_um.z : Scaled(command_um.z, above_k_um, band_um)};
  r.scale = static_cast<std::uint16_t>(above_k_um * kApproachScaleFull / band_um);
  return r;
}

}  // namespace core
