// The table image, version 4: one binary blob that the table tools write and
// both the firmware and the host HAL read. All fields are little-endian.
//
//   offset  size  field
//   0       4     magic "SSLP" (0x504C5353)
//   4       2     format version (4; version 3, with a brick directory
//                 over the whole map, version 2, without the utilities
//                 section, and version 1, without bricks, are refused)
//   6       2     header size in bytes (160)
//   8       4     image size in bytes, header included
//   12      4     CRC-32 of the whole image, computed with these 4 bytes as 0
//   16      4     machine id (hash of the machine description)
//   20      24    machine name, NUL-padded
//   44      4     flags (0)
//   48      6     nx, ny, nz (u16 each); 54: 2 bytes reserved, 0
//   56      12    map origin x, y, z (i32 µm): min corner of voxel (0,0,0)
//   68      4     ρ, voxel edge (i32 µm)
//   72      4     δ, code step (i32 µm)
//   76      8     voxel codes: offset, size (= nx*ny*nz, one u8 per voxel)
//   84      8     link table: offset, link count (32 bytes a link)
//   92      8     sphere table: offset, sphere count (16 bytes a sphere)
//   100     8     kinematics: offset, size (88 bytes, ExcavatorParams)
//   108     4     suggested minimum clearance k (i32 µm)
//   112     4     worst map slack measured by the generator (i32 µm)
//   116     4     sphere-model overapproximation β measured (i32 µm)
//   120     4     site id (hash of the site description)
//   124     4     utilities: offset (0 without utilities)
//   128     8     fine bricks: offset, size (0, 0 without bricks)
//   136     4     brick count B (<= kMaxBricks)
//   140     4     brick table count T (<= kMaxBrickTables; 0 without bricks)
//   144     1     n, fine voxels per coarse edge (2..16; 0 without bricks)
//   145     1     band: coarse codes above it have no brick
//   146     2     reserved, 0
//   148     4     δ_f, fine code step (i32 µm); ρ_f = ρ / n exactly
//   152     4     worst fine slack measured by the generator (i32 µm, <= 255 δ_f)
//   156     4     utility count U (<= kMaxUtilityCapsules, 64); section size 32 U
//
// Brick section (core/map/brick_grid.hpp), all little-endian:
//   the directory's box, 16 bytes: the first superblock (of 4^3 coarse
//     voxels) x0, y0, z0 and the box's size in superblocks bx, by, bz (u16
//     each; each size >= 1 and x0 + bx <= ceil(nx/4), alike on y and z),
//     then a reserved u32, 0;
//   D u16 directory entries, D = bx * by * bz, one per superblock of the box
//     (x fastest): a table number < T, or 0xFFFF (no brick in the
//     superblock; superblocks whose tables are identical may name the same
//     one); no voxel outside the box has a brick;
//   T * 64 u16 table entries, one per coarse voxel of the superblock
//     ((k % 4) * 16 + (j % 4) * 4 + i % 4): a brick number < B, or 0xFFFF
//     (voxels whose bricks are identical may name the same one);
//   B * n^3 u8 fine codes, brick by brick, x fastest inside a brick;
//   section size = 16 + 2 D + 128 T + B n^3 exactly.
//
// Utility record (core/clearance/utility_clearance.hpp), one capsule: ends
// a and b (x, y, z each, i32 µm, map frame, |v| <= 2^28), radius (i32 µm,
// 0 < r <= 10 m), reserved u32 0. Utilities are not in the voxel codes: the
// controller computes their clearance exactly, sticky for every link.
//
// Link record: name[16], first sphere (u32), sphere count (u32), mode (u8:
// 0 sticky, 1 slippery), 3 bytes 0, reserved u32 0.
// Sphere record: x, y, z, radius (i32 µm, link frame).
// Kinematics record: the ExcavatorParams fields in declaration order, i32 each.
// Sections start on 16-byte boundaries and never overlap.
#pragma once

#include <cstddef>
#include <cstdint>

namespace core::image {

inline constexpr std::uint32_t kMagic = 0x504C5353u;  // "SSLP" read as LE u32
inline constexpr std::uint16_t kFormatVersion = 4;
inline constexpr std::uint16_t kFormatVersionWithoutBricks = 1;     // refused with its own fault
inline constexpr std::uint16_t kFormatVersionWithoutUtilities = 2;  // refused with its own fault
inline constexpr std::uint16_t kFormatVersionWholeDirectory = 3;    // refused with its own fault
inline constexpr std::uint32_t kBrickBoxBytes = 16;                 // the brick section's first record
inline constexpr std::uint32_t kUtilityRecordBytes = 32;
inline constexpr std::uint32_t kHeaderBytes = 160;
inline constexpr std::uint32_t kLinkRecordBytes = 32;
inline constexpr std::uint32_t kSphereRecordBytes = 16;
inline constexpr std::uint32_t kKinematicsBytes = 88;
inline constexpr std::uint32_t kSectionAlign = 16;
inline constexpr std::uint32_t kMachineNameBytes = 24;
inline constexpr std::uint32_t kLinkNameBytes = 16;

namespace offset {
inline constexpr std::size_t kMagic = 0;
inline constexpr std::size_t kVersion = 4;
inline constexpr std::size_t kHeaderSize = 6;
inline constexpr std::size_t kImageSize = 8;
inline constexpr std::size_t kCrc = 12;
inline constexpr std::size_t kMachineId = 16;
inline constexpr std::size_t kMachineName = 20;
inline constexpr std::size_t kFlags = 44;
inline constexpr std::size_t kNx = 48;
inline constexpr std::size_t kNy = 50;
inline constexpr std::size_t kNz = 52;
inline constexpr std::size_t kReserved54 = 54;
inline constexpr std::size_t kOriginX = 56;
inline constexpr std::size_t kOriginY = 60;
inline constexpr std::size_t kOriginZ = 64;
inline constexpr std::size_t kVoxelUm = 68;
inline constexpr std::size_t kCodeStepUm = 72;
inline constexpr std::size_t kCodesOffset = 76;
inline constexpr std::size_t kCodesSize = 80;
inline constexpr std::size_t kLinksOffset = 84;
inline constexpr std::size_t kLinkCount = 88;
inline constexpr std::size_t kSpheresOffset = 92;
inline constexpr std::size_t kSphereCount = 96;
inline constexpr std::size_t kKinematicsOffset = 100;
inline constexpr std::size_t kKinematicsSize = 104;
inline constexpr std::size_t kSuggestedKUm = 108;
inline constexpr std::size_t kMapSlackUm = 112;
inline constexpr std::size_t kSphereBetaUm = 116;
inline constexpr std::size_t kSiteId = 120;
inline constexpr std::size_t kUtilitiesOffset = 124;
inline constexpr std::size_t kBricksOffset = 128;
inline constexpr std::size_t kBricksSize = 132;
inline constexpr std::size_t kBrickCount = 136;
inline constexpr std::size_t kBrickTableCount = 140;
inline constexpr std::size_t kBrickSubdivision = 144;
inline constexpr std::size_t kBrickBandCode = 145;
inline constexpr std::size_t kReserved146 = 146;
inline constexpr std::size_t kFineCodeStepUm = 148;
inline constexpr std::size_t kFineSlackUm = 152;
inline constexpr std::size_t kUtilityCount = 156;
}  // namespace offset

// The brick section's box record, from the section's start.
namespace brick_box_offset {
inline constexpr std::size_t kFirst = 0;      // x0, y0, z0 (u16 each)
inline constexpr std::size_t kCount = 6;      // bx, by, bz (u16 each)
inline constexpr std::size_t kReserved = 12;  // u32, 0
}  // namespace brick_box_offset

namespace link_offset {
inline constexpr std::size_t kName = 0;
inline constexpr std::size_t kFirstSphere = 16;
inline constexpr std::size_t kSphereCount = 20;
inline constexpr std::size_t kMode = 24;
}  // namespace link_offset

// Little-endian field access, independent of the host's byte order and of
// alignment.
constexpr std::uint16_t ReadU16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
constexpr std::uint32_t ReadU32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 24);
}
constexpr std::int32_t ReadI32(const std::uint8_t* p) { return static_cast<std::int32_t>(ReadU32(p)); }

constexpr void WriteU16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void WriteU32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
constexpr void WriteI32(std::uint8_t* p, std::int32_t v) { WriteU32(p, static_cast<std::uint32_t>(v)); }

// CRC-32 of an image with its CRC field taken as zero.
std::uint32_t ComputeImageCrc(const std::uint8_t* image, std::size_t size);

}  // namespace core::image
