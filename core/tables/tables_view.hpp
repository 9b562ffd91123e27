// Validated access to a table image (see image_format.hpp). The firmware
// calls ParseTablesImage once at boot and refuses motion unless it returns
// kOk; the host HAL does the same with an image loaded from a file.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/clearance/utility_clearance.hpp"
#include "core/kinematics/excavator_params.hpp"
#include "core/map/voxel_map.hpp"
#include "core/model/sphere_model.hpp"
#include "core/status.hpp"
#include "core/tables/image_format.hpp"

namespace core {

// Why an image was refused, precise enough for an operator's message.
enum class ImageFault : std::uint8_t {
  kNone = 0,
  kTruncated,  // fewer bytes than the header or the declared size
  kBadMagic,
  kBadVersion,
  kBadHeaderSize,
  kBadCrc,
  kWrongMachine,
  kMisaligned,      // image base not 4-byte aligned
  kBadSection,      // a section outside the image, overlapping, or unaligned
  kBadMapGeometry,  // dims, ρ, δ or origin rejected by VoxelMapView
  kBadLinks,        // link table inconsistent with the sphere table
  kCapacity,        // more links or spheres than this build holds
  kBadSphere,       // a radius <= 0 or above the limit
  kBadKinematics,   // the section's size, or kinematics without the excavator's 5 links
  // The meaning of a CRC-valid image: every field against its documented
  // range (docs/table-tools.md, "Field ranges").
  kFlagsNonzero,     // no flag is defined in version 1
  kReservedNonzero,  // a reserved header or link-record byte is not 0
  kBadName,          // a name holds a control character, or bytes after its NUL padding
  kSuggestedKOutOfRange,
  kMapSlackOutOfRange,
  kSphereBetaOutOfRange,
  kLinkWithoutSpheres,  // such a link would never be checked
  kSphereCentreOutOfRange,
  kKinematicsOutOfRange,  // a length, an offset or the base position
  kJointLimitsInverted,   // a joint's minimum above its maximum
  kJointRateOutOfRange,
  kFormatVersion1,  // the previous format, without bricks: rebuild the image
  kBadBricks,       // the brick section: n, δ_f, slack, sizes or an index out of range
  kFormatVersion2,  // the previous format, without the utilities section: rebuild the image
  kBadUtility,      // a utility record: an end beyond ±2^28 µm, a radius out of 0 < r <= 10 m, reserved bytes
  kFormatVersion3,  // the previous format, with a brick directory over the whole map: rebuild the image
};
inline constexpr ImageFault kLastImageFault = ImageFault::kFormatVersion3;

const char* ImageFaultName(ImageFault fault);
Status ImageFaultStatus(ImageFault fault);

// The documented ranges of an image's fields, beyond what the map view
// checks (core/map/voxel_map.hpp). Chosen so that nothing the controller
// computes from an accepted image can overflow: with them every joint's
// reach (InitController) is below 161 m, and a sphere's world position
// below 1180 m per axis, both far inside int32 µm (2147 m); the machine
// format's own ranges (docs/machine-format.md) lie within these.
namespace image {
inline constexpr std::int32_t kMinSuggestedKUm = 1000;     // 1 mm; 0 means "no suggestion"
inline constexpr std::int32_t kMaxSuggestedKUm = 5000000;  // 5 m (the machine format's limit)
inline constexpr std::int32_t kMaxSphereBetaUm = 2 * kMaxSphereRadiusUm;
inline constexpr std::int32_t kMaxSphereCentreUm = 50000000;    // |x|, |y|, |z| in the link frame: 50 m
inline constexpr std::int32_t kMaxLinkLengthUm = 30000000;      // boom, stick, bucket: 0 < L <= 30 m
inline constexpr std::int32_t kMaxBoomOffsetUm = 10000000;      // swing height, boom foot x, z: |v| <= 10 m
inline constexpr std::int32_t kMaxBasePositionUm = 1000000000;  // base position: |v| <= 1000 m per axis
inline constexpr std::int32_t kMaxJointRatePerS = INT32_MAX;    // just under 180°/s as a binary angle, > 0
}  // namespace image

// Pass as expected_machine_id to accept any machine (inspection tools only).
inline constexpr std::uint32_t kAnyMachine = 0;

struct TablesInfo {
  std::uint16_t format_version;
  std::uint32_t image_bytes;
  std::uint32_t crc32;
  std::uint32_t machine_id;
  char machine_name[image::kMachineNameBytes + 1];
  std::uint32_t site_id;
  std::int32_t suggested_k_um;
  std::int32_t map_slack_um;
  std::int32_t sphere_beta_um;
  std::int32_t fine_slack_um;  // 0 without bricks
  std::uint32_t brick_count;
  std::uint32_t brick_table_count;
  std::uint32_t brick_bytes;  // the brick section's size
  std::uint32_t utility_count;
};

struct TablesView {
  TablesInfo info;
  VoxelMapView map;
  ManipulatorModel model;
  char link_names[kMaxLinks][image::kLinkNameBytes + 1];
  ExcavatorParams kinematics;
  bool has_kinematics;
  const std::uint8_t* utility_records;  // info.utility_count records of kUtilityRecordBytes, validated
};

// Utility i (< info.utility_count) of a parsed view, decoded.
CapsuleUm UtilityCapsuleAt(const TablesView& view, std::uint32_t i);

// Checks, in order: size, magic, version, header size, declared size, CRC,
// machine identity, alignment, flags, reserved fields, names, sections, map
// geometry, measured values (k, slack, β), bricks, links, spheres,
// kinematics, utilities. The
// view points into `image`, which must outlive it. On any fault `out` is
// left default-constructed (no links, an empty map), and `fault_at` is the
// byte offset in the image of the field that was refused (0 for a fault of
// the whole image: truncation, CRC, alignment).
// Cost: one CRC pass over the image plus O(links + spheres + brick index).
Status ParseTablesImage(const std::uint8_t* image, std::size_t available_bytes, std::uint32_t expected_machine_id,
                        TablesView& out, ImageFault& fault, std::uint32_t& fault_at);
// The same, without the offset.
Status ParseTablesImage(const std::uint8_t* image, std::size_t available_bytes, std::uint32_t expected_machine_id,
                        TablesView& out, ImageFault& fault);

}  // namespace core
