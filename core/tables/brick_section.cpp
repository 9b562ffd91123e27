#include "core/tables/brick_section.hpp"

#include "core/tables/image_format.hpp"

namespace core {
namespace {

using image::ReadI32;
using image::ReadU16;
using image::ReadU32;

ImageFault Refuse(ImageFault why, std::size_t field, std::uint32_t& at) {
  at = static_cast<std::uint32_t>(field);
  return why;
}

bool InRange(std::int32_t v, std::int32_t lo, std::int32_t hi) { return v >= lo && v <= hi; }

}  // namespace

// The brick section (image_format.hpp): counts within the capacities, the
// geometry against the coarse map, the size exact, every index bounded (the
// map view checks the indices). No bricks: every brick field 0.
ImageFault ReadBrickSection(const std::uint8_t* img, std::uint32_t section_offset, std::uint32_t section_size,
                            VoxelMapView& map, std::uint32_t& at) {
  const std::uint32_t count = ReadU32(img + image::offset::kBrickCount);
  const std::uint32_t tables = ReadU32(img + image::offset::kBrickTableCount);
  const std::uint32_t n = img[image::offset::kBrickSubdivision];
  const std::uint8_t band = img[image::offset::kBrickBandCode];
  const std::int32_t fine_step = ReadI32(img + image::offset::kFineCodeStepUm);
  const std::int32_t fine_slack = ReadI32(img + image::offset::kFineSlackUm);
  if (count == 0) {
    const bool empty = tables == 0 && n == 0 && band == 0 && fine_step == 0 && fine_slack == 0 && section_size == 0;
    return empty ? ImageFault::kNone : Refuse(ImageFault::kBadBricks, image::offset::kBrickCount, at);
  }
  if (count > kMaxBricks) return Refuse(ImageFault::kCapacity, image::offset::kBrickCount, at);
  if (tables > kMaxBrickTables) return Refuse(ImageFault::kCapacity, image::offset::kBrickTableCount, at);
  if (n < kMinBrickSubdivision || n > kMaxBrickSubdivision || map.geometry().voxel_um % static_cast<std::int32_t>(n)) {
    return Refuse(ImageFault::kBadBricks, image::offset::kBrickSubdivision, at);
  }
  if (!InRange(fine_step, kMinCodeStepUm, kMaxCodeStepUm)) {
    return Refuse(ImageFault::kBadBricks, image::offset::kFineCodeStepUm, at);
  }
  if (!InRange(fine_slack, 0, kCodeMax * fine_step))
    return Refuse(ImageFault::kBadBricks, image::offset::kFineSlackUm, at);
  if (section_size < image::kBrickBoxBytes) return Refuse(ImageFault::kBadBricks, image::offset::kBricksSize, at);
  const std::uint8_t* box = img + section_offset;
  if (ReadU32(box + image::brick_box_offset::kReserved) != 0) {
    return Refuse(ImageFault::kReservedNonzero, section_offset + image::brick_box_offset::kReserved, at);
  }
  BrickGrid grid;
  // Each u16: the product stays below 2^48, and the box's bounds against the
  // map are WithBricks' to check.
  std::uint64_t directory64 = 1;
  for (std::size_t a = 0; a < 3; ++a) {
    grid.box_first[a] = ReadU16(box + image::brick_box_offset::kFirst + 2 * a);
    grid.box_count[a] = ReadU16(box + image::brick_box_offset::kCount + 2 * a);
    directory64 *= grid.box_count[a];
  }
  if (directory64 > section_size) return Refuse(ImageFault::kBadBricks, image::offset::kBricksSize, at);
  const auto directory = static_cast<std::uint32_t>(directory64);
  const std::uint64_t expected = image::kBrickBoxBytes + 2 * std::uint64_t{directory} +
                                 2 * std::uint64_t{kBrickTableEntries} * tables + std::uint64_t{count} * n * n * n;
  if (section_size != expected) return Refuse(ImageFault::kBadBricks, image::offset::kBricksSize, at);
  // Two-byte entries 16 bytes after a 16-byte aligned offset: aligned u16
  // reads on the little-endian targets we build for, as the sphere records are.
  const auto* dir = reinterpret_cast<const std::uint16_t*>(img + section_offset + image::kBrickBoxBytes);
  const VoxelGridGeometry& g = map.geometry();
  grid.subdivision = n;
  grid.fine_voxel_um = g.voxel_um / static_cast<std::int32_t>(n);
  grid.fine_code_step_um = fine_step;
  grid.band_max_code = band;
  grid.brick_count = count;
  grid.table_count = tables;
  grid.directory_count = directory;
  grid.directory = dir;
  grid.tables = dir + directory;
  grid.codes = img + section_offset + image::kBrickBoxBytes + 2 * std::size_t{directory} +
               2 * std::size_t{kBrickTableEntries} * tables;
  const Result<VoxelMapView> with = map.WithBricks(grid);
  if (!with.ok()) return Refuse(ImageFault::kBadBricks, image::offset::kBricksOffset, at);
  map = with.value();
  return ImageFault::kNone;
}

}  // namespace core
