// Fine bricks of a voxel map (voxel_map.hpp): where a surface is near, a
// coarse voxel of edge ρ is split into n^3 fine voxels of edge ρ_f = ρ / n,
// each with its own u8 code. What a lookup relies on: code * δ_f - hd_f
// (hd_f = HalfDiagonalUm(ρ_f)) never exceeds the distance from any point of
// the fine voxel ([f ρ_f, (f + 1) ρ_f) from the coarse voxel's min corner)
// to the obstacles. The generator stores the gap from the fine voxel's cube
// to the obstacles plus hd_f, where it knows the obstacle's shape, and
// otherwise the distance from the voxel's centre (origin of the coarse voxel
// + f * ρ_f + floor(ρ_f / 2)); both keep that promise. x varies fastest
// inside a brick.
//
// The index is two-level, so that it costs almost nothing where there are no
// bricks: one u16 per superblock of 4 x 4 x 4 coarse voxels (the directory)
// names a table of 64 u16 brick numbers, one per coarse voxel of that
// superblock, or kNoBrick. A lookup is two u16 reads and one byte read. The
// directory covers only the box of superblocks that hold bricks: outside it
// no voxel has one, and a site's bricks near its stencils leave most of a
// large map without a directory entry.
// Voxels with identical bricks may name the same brick, and superblocks with
// identical tables the same table, which is how a plane face's many bricks
// fit in a small section.
#pragma once

#include <cstdint>

namespace core {

inline constexpr std::uint16_t kNoBrick = 0xFFFF;
inline constexpr std::uint32_t kBrickSuperblockEdge = 4;
inline constexpr std::uint32_t kBrickTableEntries = 64;  // superblock edge^3
// Compile-time capacities (u16 indices, kNoBrick excluded).
inline constexpr std::uint32_t kMaxBricks = 0xFFFE;
inline constexpr std::uint32_t kMaxBrickTables = 0xFFFE;
inline constexpr std::uint32_t kMinBrickSubdivision = 2;
inline constexpr std::uint32_t kMaxBrickSubdivision = 16;

struct BrickGrid {
  std::uint32_t subdivision = 0;       // n, fine voxels per coarse edge
  std::int32_t fine_voxel_um = 0;      // ρ_f = ρ / n exactly
  std::int32_t fine_code_step_um = 0;  // δ_f
  std::uint8_t band_max_code = 0;      // coarse codes above this have no brick
  std::uint32_t brick_count = 0;       // 0: no bricks
  std::uint32_t table_count = 0;
  // The directory's box, in superblocks: the first one on each axis and how
  // many (each >= 1); directory_count = box_count[0] * box_count[1] * box_count[2].
  std::uint32_t box_first[3] = {0, 0, 0};
  std::uint32_t box_count[3] = {0, 0, 0};
  std::uint32_t directory_count = 0;
  const std::uint16_t* directory = nullptr;
  const std::uint16_t* tables = nullptr;  // table_count * 64
  const std::uint8_t* codes = nullptr;    // brick_count * n^3
};

}  // namespace core
