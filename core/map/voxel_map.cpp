#include "core/map/voxel_map.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {

std::int32_t HalfDiagonalUm(std::int32_t edge_um) {
  const std::uint64_t half_edge = (static_cast<std::uint64_t>(edge_um) + 1) / 2;
  return static_cast<std::int32_t>(fx::IsqrtCeil64(3 * half_edge * half_edge));
}

namespace {

bool EntriesBelow(const std::uint16_t* entries, std::uint32_t count, std::uint32_t limit) {
  for (std::uint32_t e = 0; e < count; ++e) {  // bounded by the checked counts
    if (entries[e] != kNoBrick && entries[e] >= limit) return false;
  }
  return true;
}

}  // namespace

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
  view.half_diagonal_um_ = HalfDiagonalUm(geometry.voxel_um);
  return view;
}

Result<VoxelMapView> VoxelMapView::WithBricks(const BrickGrid& b) const {
  if (codes_ == nullptr) return Status::kInvalidArgument;
  VoxelMapView view = *this;
  if (b.brick_count == 0) {  // no bricks: the coarse map alone
    view.bricks_ = BrickGrid{};
    view.band_limit_ = -1;
    return view;
  }
  if (b.subdivision < kMinBrickSubdivision || b.subdivision > kMaxBrickSubdivision) return Status::kInvalidArgument;
  if (b.fine_voxel_um < kMinVoxelUm || std::int64_t{b.fine_voxel_um} * b.subdivision != geometry_.voxel_um) {
    return Status::kInvalidArgument;
  }
  if (b.fine_code_step_um < kMinCodeStepUm || b.fine_code_step_um > kMaxCodeStepUm) return Status::kInvalidArgument;
  if (b.directory == nullptr || b.tables == nullptr || b.codes == nullptr) return Status::kInvalidArgument;
  if (b.brick_count > kMaxBricks || b.table_count > kMaxBrickTables || b.table_count == 0) return Status::kOutOfRange;
  const std::uint32_t e = kBrickSuperblockEdge;
  const std::uint32_t superblocks[3] = {(std::uint32_t{geometry_.nx} + e - 1) / e,
                                        (std::uint32_t{geometry_.ny} + e - 1) / e,
                                        (std::uint32_t{geometry_.nz} + e - 1) / e};
  std::uint64_t box_entries = 1;
  for (int a = 0; a < 3; ++a) {  // in 64 bits: first + count must not wrap
    if (b.box_count[a] == 0 || std::uint64_t{b.box_first[a]} + b.box_count[a] > superblocks[a]) {
      return Status::kOutOfRange;
    }
    box_entries *= b.box_count[a];
  }
  if (std::uint64_t{b.directory_count} != box_entries) return Status::kOutOfRange;
  if (!EntriesBelow(b.directory, b.directory_count, b.table_count)) return Status::kOutOfRange;
  if (!EntriesBelow(b.tables, b.table_count * kBrickTableEntries, b.brick_count)) return Status::kOutOfRange;
  view.bricks_ = b;
  view.brick_bytes_ = b.subdivision * b.subdivision * b.subdivision;
  view.fine_half_diagonal_um_ = HalfDiagonalUm(b.fine_voxel_um);
  view.band_limit_ = b.band_max_code;
  return view;
}

Vec3Um VoxelMapView::CentreOf(const VoxelIndex& v) const {
  const std::int64_t half = geometry_.voxel_um / 2;  // floor: the documented centre
  return {fx::SaturateToInt32(geometry_.origin_um.x + std::int64_t{v.i} * geometry_.voxel_um + half),
          fx::SaturateToInt32(geometry_.origin_um.y + std::int64_t{v.j} * geometry_.voxel_um + half),
          fx::SaturateToInt32(geometry_.origin_um.z + std::int64_t{v.k} * geometry_.voxel_um + half)};
}

}  // namespace core
