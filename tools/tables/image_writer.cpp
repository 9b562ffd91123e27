#include "tools/tables/image_writer.hpp"

#include <cstring>

#include "core/clearance/cluster_bounds.hpp"
#include "core/tables/image_format.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/tables/sphere_order.hpp"

namespace tools {
namespace {

using namespace core::image;

std::uint32_t AlignUp(std::uint64_t v) {
  return static_cast<std::uint32_t>((v + kSectionAlign - 1) / kSectionAlign * kSectionAlign);
}

void PutName(std::uint8_t* dst, const std::string& name, std::size_t capacity, const char* what) {
  if (name.size() > capacity) {
    throw ToolError("", what, "name \"" + name + "\" is longer than " + std::to_string(capacity) + " bytes");
  }
  std::memcpy(dst, name.data(), name.size());
}

// The controller's capacities: its link and sphere arrays are fixed-size.
void CheckCapacity(const ImageContents& c, std::uint64_t sphere_count) {
  if (c.links.size() > core::kMaxLinks) {
    throw ToolError("", "links",
                    std::to_string(c.links.size()) + " links exceed the controller's capacity of " +
                        std::to_string(core::kMaxLinks));
  }
  if (sphere_count > core::kMaxSpheres) {
    throw ToolError("", "spheres",
                    std::to_string(sphere_count) + " spheres exceed the controller's capacity of " +
                        std::to_string(core::kMaxSpheres) + "; use a coarser sphere accuracy");
  }
}

// Where each section lies: header, codes, link records, sphere records,
// kinematics, each aligned to kSectionAlign.
struct ImageLayout {
  std::uint32_t codes_offset, links_offset, spheres_offset, kin_offset, kin_size, bricks_offset, bricks_size;
  std::uint32_t utilities_offset;
  std::uint64_t total;
};

ImageLayout LayOut(const ImageContents& c, const BrickDirectoryBox& box, std::uint64_t voxels,
                   std::uint64_t sphere_count) {
  const std::uint32_t codes_offset = kHeaderBytes;
  const std::uint32_t links_offset = AlignUp(codes_offset + voxels);
  const std::uint32_t spheres_offset = AlignUp(links_offset + c.links.size() * kLinkRecordBytes);
  const std::uint32_t kin_offset = AlignUp(spheres_offset + sphere_count * kSphereRecordBytes);
  const std::uint32_t kin_size = c.kinematics ? kKinematicsBytes : 0;
  const std::uint64_t bricks_size = c.bricks.SectionBytes(box);
  const std::uint64_t bricks_offset = AlignUp(std::uint64_t{kin_offset} + kin_size);
  const std::uint64_t utilities_offset = AlignUp(bricks_offset + bricks_size);
  const std::uint64_t utilities_size = c.utilities.size() * std::uint64_t{kUtilityRecordBytes};
  const std::uint64_t total = AlignUp(utilities_offset + utilities_size);
  if (total > 0xFFFFFFFFull) throw ToolError("", "image", "image would exceed 4 GiB");
  return {codes_offset,
          links_offset,
          spheres_offset,
          kin_offset,
          kin_size,
          static_cast<std::uint32_t>(bricks_size ? bricks_offset : 0),
          static_cast<std::uint32_t>(bricks_size),
          static_cast<std::uint32_t>(utilities_size ? utilities_offset : 0),
          total};
}

// Every header field but the CRC.
void WriteHeader(const ImageContents& c, const ImageLayout& layout, std::uint64_t voxels, std::uint64_t sphere_count,
                 std::uint8_t* h) {
  const auto& g = c.geometry;
  WriteU32(h + offset::kMagic, kMagic);
  WriteU16(h + offset::kVersion, kFormatVersion);
  WriteU16(h + offset::kHeaderSize, static_cast<std::uint16_t>(kHeaderBytes));
  WriteU32(h + offset::kImageSize, static_cast<std::uint32_t>(layout.total));
  WriteU32(h + offset::kMachineId, c.machine_id);
  PutName(h + offset::kMachineName, c.machine_name, kMachineNameBytes, "machine name");
  WriteU16(h + offset::kNx, g.nx);
  WriteU16(h + offset::kNy, g.ny);
  WriteU16(h + offset::kNz, g.nz);
  WriteI32(h + offset::kOriginX, g.origin_um.x);
  WriteI32(h + offset::kOriginY, g.origin_um.y);
  WriteI32(h + offset::kOriginZ, g.origin_um.z);
  WriteI32(h + offset::kVoxelUm, g.voxel_um);
  WriteI32(h + offset::kCodeStepUm, g.code_step_um);
  WriteU32(h + offset::kCodesOffset, layout.codes_offset);
  WriteU32(h + offset::kCodesSize, static_cast<std::uint32_t>(voxels));
  WriteU32(h + offset::kLinksOffset, layout.links_offset);
  WriteU32(h + offset::kLinkCount, static_cast<std::uint32_t>(c.links.size()));
  WriteU32(h + offset::kSpheresOffset, layout.spheres_offset);
  WriteU32(h + offset::kSphereCount, static_cast<std::uint32_t>(sphere_count));
  WriteU32(h + offset::kKinematicsOffset, layout.kin_size ? layout.kin_offset : 0);
  WriteU32(h + offset::kKinematicsSize, layout.kin_size);
  WriteI32(h + offset::kSuggestedKUm, c.suggested_k_um);
  WriteI32(h + offset::kMapSlackUm, c.map_slack_um);
  WriteI32(h + offset::kSphereBetaUm, c.sphere_beta_um);
  WriteU32(h + offset::kSiteId, c.site_id);
  WriteU32(h + offset::kUtilitiesOffset, layout.utilities_offset);
  WriteU32(h + offset::kUtilityCount, static_cast<std::uint32_t>(c.utilities.size()));
  if (layout.bricks_size == 0) return;  // every brick field 0
  WriteU32(h + offset::kBricksOffset, layout.bricks_offset);
  WriteU32(h + offset::kBricksSize, layout.bricks_size);
  WriteU32(h + offset::kBrickCount, c.bricks.BrickCount());
  WriteU32(h + offset::kBrickTableCount, c.bricks.TableCount());
  h[offset::kBrickSubdivision] = static_cast<std::uint8_t>(c.bricks.subdivision);
  h[offset::kBrickBandCode] = c.bricks.band_max_code;
  WriteI32(h + offset::kFineCodeStepUm, c.bricks.fine_code_step_um);
  WriteI32(h + offset::kFineSlackUm, c.bricks.fine_slack_um);
}

// The brick section: the directory's box, the directory, tables, codes
// (image_format.hpp).
void WriteBricks(const BrickData& b, const BrickDirectoryBox& box, std::uint8_t* dst) {
  for (int a = 0; a < 3; ++a) {
    WriteU16(dst + brick_box_offset::kFirst + 2 * a, static_cast<std::uint16_t>(box.first[a]));
    WriteU16(dst + brick_box_offset::kCount + 2 * a, static_cast<std::uint16_t>(box.count[a]));
  }
  dst += kBrickBoxBytes;  // the reserved word stays 0
  for (const std::uint16_t d : box.entries) {
    WriteU16(dst, d);
    dst += 2;
  }
  for (const std::uint16_t t : b.tables) {
    WriteU16(dst, t);
    dst += 2;
  }
  if (!b.codes.empty()) std::memcpy(dst, b.codes.data(), b.codes.size());
}

void CheckBricks(const BrickData& b, const BrickDirectoryBox& box) {
  if (b.BrickCount() > core::kMaxBricks || b.TableCount() > core::kMaxBrickTables) {
    throw ToolError("", "bricks",
                    std::to_string(b.BrickCount()) + " bricks in " + std::to_string(b.TableCount()) +
                        " tables exceed the controller's capacity of " + std::to_string(core::kMaxBricks) +
                        "; use a narrower fine_band_m or a coarser fine_voxel");
  }
  if (b.BrickCount() != 0 && box.entries.empty()) {
    throw ToolError("", "bricks",
                    std::to_string(b.BrickCount()) + " bricks, but no directory entry names a table of them");
  }
}

// The link records and, per link, its spheres.
void WriteLinksAndSpheres(const ImageContents& c, const ImageLayout& layout, std::uint8_t* h) {
  std::uint32_t first = 0;
  std::uint8_t* sp = h + layout.spheres_offset;
  for (std::size_t l = 0; l < c.links.size(); ++l) {
    std::uint8_t* rec = h + layout.links_offset + l * kLinkRecordBytes;
    PutName(rec + link_offset::kName, c.links[l].name, kLinkNameBytes, "link name");
    WriteU32(rec + link_offset::kFirstSphere, first);
    WriteU32(rec + link_offset::kSphereCount, static_cast<std::uint32_t>(c.links[l].spheres.size()));
    rec[link_offset::kMode] = c.links[l].mode == core::LinkMode::kSlippery ? 1 : 0;
    // Compact groups of the core's cluster size: cheaper culling (sphere_order.hpp).
    for (const auto& s : ClusterOrder(c.links[l].spheres, core::kClusterSize)) {
      WriteI32(sp + 0, s.centre_um.x);
      WriteI32(sp + 4, s.centre_um.y);
      WriteI32(sp + 8, s.centre_um.z);
      WriteI32(sp + 12, s.radius_um);
      sp += kSphereRecordBytes;
    }
    first += static_cast<std::uint32_t>(c.links[l].spheres.size());
  }
}

// The kinematics section at dst: 22 int32 fields, the geometry, then per
// joint its minimum, maximum and maximum rate.
void WriteKinematics(const core::ExcavatorParams& p, std::uint8_t* dst) {
  std::int32_t f[kKinematicsBytes / 4] = {
      p.base_position_um.x, p.base_position_um.y, p.base_position_um.z, p.base_heading.raw, p.swing_height_um,
      p.boom_foot_x_um,     p.boom_foot_z_um,     p.boom_length_um,     p.stick_length_um,  p.bucket_length_um};
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
    f[10 + j] = p.joint_min[j].raw;
    f[14 + j] = p.joint_max[j].raw;
    f[18 + j] = p.joint_rate_max_per_s[j].raw;
  }
  for (std::uint32_t i = 0; i < kKinematicsBytes / 4; ++i) WriteI32(dst + 4 * i, f[i]);
}

// The utility records (image_format.hpp); every capsule within the core's
// ranges, at most its capacity.
void CheckUtilities(const std::vector<core::CapsuleUm>& utilities) {
  if (utilities.size() > core::kMaxUtilityCapsules) {
    throw ToolError("", "pipes",
                    std::to_string(utilities.size()) + " pipe segments exceed the controller's capacity of " +
                        std::to_string(core::kMaxUtilityCapsules) + "; merge collinear segments or split the site");
  }
  for (std::size_t i = 0; i < utilities.size(); ++i) {
    if (!core::CapsuleInRange(utilities[i])) {
      throw ToolError("", "pipes",
                      "pipe segment " + std::to_string(i) +
                          " is out of range: expected ends within 268 m of the map frame's origin and a radius of "
                          "0 < r <= 10 m");
    }
  }
}

void WriteUtilities(const std::vector<core::CapsuleUm>& utilities, std::uint8_t* dst) {
  for (const core::CapsuleUm& c : utilities) {
    const std::int32_t f[7] = {c.a_um.x, c.a_um.y, c.a_um.z, c.b_um.x, c.b_um.y, c.b_um.z, c.radius_um};
    for (std::uint32_t i = 0; i < 7; ++i) WriteI32(dst + 4 * i, f[i]);
    dst += kUtilityRecordBytes;  // the reserved word stays 0
  }
}

}  // namespace

std::uint32_t Fnv1a32(const std::string& text) {
  std::uint32_t h = 2166136261u;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 16777619u;
  }
  return h == 0 ? 1u : h;
}

std::vector<std::uint8_t> BuildTablesImage(const ImageContents& c) {
  const auto& g = c.geometry;
  const std::uint64_t voxels = std::uint64_t{g.nx} * g.ny * g.nz;
  if (c.codes.size() != voxels) {
    throw ToolError("", "voxel codes",
                    "expected " + std::to_string(voxels) + " codes, have " + std::to_string(c.codes.size()));
  }
  std::uint64_t sphere_count = 0;
  for (const auto& l : c.links) sphere_count += l.spheres.size();
  CheckCapacity(c, sphere_count);
  const BrickDirectoryBox box = c.bricks.Box(g.nx, g.ny, g.nz);
  CheckBricks(c.bricks, box);
  CheckUtilities(c.utilities);
  const ImageLayout layout = LayOut(c, box, voxels, sphere_count);

  std::vector<std::uint8_t> img(layout.total, 0);
  std::uint8_t* h = img.data();
  WriteHeader(c, layout, voxels, sphere_count, h);
  std::memcpy(h + layout.codes_offset, c.codes.data(), c.codes.size());
  WriteLinksAndSpheres(c, layout, h);
  if (c.kinematics) WriteKinematics(*c.kinematics, h + layout.kin_offset);
  if (layout.bricks_size != 0) WriteBricks(c.bricks, box, h + layout.bricks_offset);
  if (!c.utilities.empty()) WriteUtilities(c.utilities, h + layout.utilities_offset);
  WriteU32(h + offset::kCrc, ComputeImageCrc(img.data(), img.size()));
  return img;
}

}  // namespace tools
