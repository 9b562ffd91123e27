// Validated access to a table image (see image_format.hpp). The firmware
// calls ParseTablesImage once at boot and refuses motion unless it returns
// kOk; the host HAL does the same with an image loaded from a file.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/kinematics/excavator_params.hpp"
#include "core/map/voxel_map.hpp"
#include "core/model/sphere_model.hpp"
#include "core/status.hpp"
#include "core/tables/image_format.hpp"

namespace core {

// Why an image was refused, precise enough for an operator's message.
enum class ImageFault : std::uint8_t {
  kNone = 0,
  kTruncated,        // fewer bytes than the header or the declared size
  kBadMagic,
  kBadVersion,
  kBadHeaderSize,
  kBadCrc,
  kWrongMachine,
  kMisaligned,       // image base not 4-byte aligned
  kBadSection,       // a section outside the image, overlapping, or unaligned
  kBadMapGeometry,   // dims, ρ, δ or origin rejected by VoxelMapView
  kBadLinks,         // link table inconsistent with the sphere table
  kCapacity,         // more links or spheres than this build holds
  kBadSphere,        // a radius <= 0 or above the limit
  kBadKinematics,
};

const char* ImageFaultName(ImageFault fault);
Status ImageFaultStatus(ImageFault fault);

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
};

struct TablesView {
  TablesInfo info;
  VoxelMapView map;
  ManipulatorModel model;
  char link_names[kMaxLinks][image::kLinkNameBytes + 1];
  ExcavatorParams kinematics;
  bool has_kinematics;
};

// Checks, in order: size, magic, version, header size, declared size, CRC,
// machine identity, alignment, sections, map geometry, links, spheres,
// kinematics. The view points into `image`, which must outlive it. On any
// fault `out` is left default-constructed (no links, an empty map).
// Cost: one CRC pass over the image plus O(links + spheres).
Status ParseTablesImage(const std::uint8_t* image, std::size_t available_bytes, std::uint32_t expected_machine_id,
                        TablesView& out, ImageFault& fault);

}  // namespace core
