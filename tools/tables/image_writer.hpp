// Writes the table image that core/tables/tables_view.hpp reads (layout in
// core/tables/image_format.hpp): the one format with two consumers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/clearance/utility_clearance.hpp"
#include "core/kinematics/excavator_params.hpp"
#include "core/map/voxel_map.hpp"
#include "core/model/sphere_model.hpp"
#include "tools/common/brick_data.hpp"

namespace tools {

struct ImageLink {
  std::string name;  // at most 16 bytes
  core::LinkMode mode = core::LinkMode::kSticky;
  std::vector<core::SphereUm> spheres;  // link frame
};

struct ImageContents {
  std::uint32_t machine_id = 0;
  std::string machine_name;  // at most 24 bytes
  std::uint32_t site_id = 0;
  core::VoxelGridGeometry geometry{};
  std::vector<std::uint8_t> codes;  // nx * ny * nz, x fastest
  std::vector<ImageLink> links;
  std::optional<core::ExcavatorParams> kinematics;
  std::int32_t suggested_k_um = 0;
  std::int32_t map_slack_um = 0;
  std::int32_t sphere_beta_um = 0;
  BrickData bricks;  // none by default
  // Buried utilities, map frame (core/clearance/utility_clearance.hpp): not
  // in the codes; the controller treats them as sticky for every link.
  std::vector<core::CapsuleUm> utilities;
};

// Lays out and CRCs the image. Each link's spheres are written in
// ClusterOrder (tools/tables/sphere_order.hpp), not in the given order. Throws ToolError when a name is too long or a
// capacity of the core (links, spheres) would be exceeded.
std::vector<std::uint8_t> BuildTablesImage(const ImageContents& contents);

// FNV-1a, 32 bit: the identity of a description file's canonical content.
// Never 0 (0 means "any machine" to the parser).
std::uint32_t Fnv1a32(const std::string& text);

}  // namespace tools
