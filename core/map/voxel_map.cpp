#include "core/map/voxel_map.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {

Result<VoxelMapView> VoxelMapView::Create(const VoxelGridGeometry& geometry, const std::uint8_t* codes,
                                          std::size_t code_count) {
  if (codes == nullptr) return Status::kInvalidArgument;
  if (geometry.nx == 0 || geometry.ny == 0 || geometry.nz == 0) return Status::kInvalidArgument;
  if (geometry.voxel_um < kMinVoxelUm || geometry.voxel_um > kMaxVoxelUm) return Status::kInvalidArgument;
  if (geometry.code_step_um < kMinCodeStepUm || geometry.code_step_um > kMaxCodeStepUm) {
    return Status::kInvalidArgument;
  }
  // In 64 bits: on a 32-bit target nx * ny * nz can exceed size_t and wrap
  // to a small count, which would then pass and let CodeAt read past codes.
  const std::uint64_t expected = std::uint64_t{geometry.nx} * geometry.ny * geometry.nz;
  if (std::uint64_t{code_count} != expected) return Status::kOutOfRange;
  const std::int64_t corners[3][2] = {
      {geometry.origin_um.x, std::int64_t{geometry.origin_um.x} + std::int64_t{geometry.nx} * geometry.voxel_um},
      {geometry.origin_um.y, std::int64_t{geometry.origin_um.y} + std::int64_t{geometry.ny} * geometry.voxel_um},
      {geometry.origin_um.z, std::int64_t{geometry.origin_um.z} + std::int64_t{geometry.nz} * geometry.voxel_um}};
  for (const auto& axis : corners) {
    for (const std::int64_t c : axis) {
      if (c > kMaxMapExtentUm || c < -kMaxMapExtentUm) return Status::kOutOfRange;
    }
  }
  VoxelMapView view;
  view.geometry_ = geometry;
  view.codes_ = codes;
  // A point is at most ceil(ρ/2) from the centre on each axis (the centre is
  // at floor(ρ/2)), so ceil(√3 * ceil(ρ/2)) bounds its distance; rounding up
  // keeps every clearance built on it safe.
  const std::uint64_t half_edge = (static_cast<std::uint64_t>(geometry.voxel_um) + 1) / 2;
  view.half_diagonal_um_ = static_cast<std::int32_t>(fx::IsqrtCeil64(3 * half_edge * half_edge));
  return view;
}

Vec3Um VoxelMapView::CentreOf(const VoxelIndex& v) const {
  const std::int64_t half = geometry_.voxel_um / 2;  // floor: the documented centre
  return {fx::SaturateToInt32(geometry_.origin_um.x + std::int64_t{v.i} * geometry_.voxel_um + half),
          fx::SaturateToInt32(geometry_.origin_um.y + std::int64_t{v.j} * geometry_.voxel_um + half),
          fx::SaturateToInt32(geometry_.origin_um.z + std::int64_t{v.k} * geometry_.voxel_um + half)};
}

}  // namespace core
