// The one rotation type of the host tools, and their one roll-pitch-yaw
// convention: site obstacles (site::Pose), machine parts
// (machine::Part) and posed meshes (mesh::Transformed) all rotate through
// it, so a description file's rpy_deg means the same everywhere.
#pragma once

#include "tools/common/vec3.hpp"

namespace tools {

// A rotation matrix; its columns are the rotated frame's axes expressed in
// the parent frame.
struct Rot3 {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

  // Roll-pitch-yaw in radians, about the fixed parent axes: roll about x
  // first, then pitch about y, then yaw about z, R = Rz(yaw) * Ry(pitch) *
  // Rx(roll). Entries within 1e-15 of 0, 1 or -1 are snapped to exactly that
  // value, so axis-aligned poses (a 90° yaw, say) give exact 0 entries
  // instead of 6e-17 and keep faces exactly flat.
  static Rot3 FromRpy(const Vec3& rpy_rad);
  // Some rotation taking local z onto `axis` (any length but 0); which one
  // about that axis is unspecified. Not snapped.
  static Rot3 FromZAxis(const Vec3& axis);

  Vec3 Apply(const Vec3& local) const;          // R * v: local -> parent
  Vec3 ApplyInverse(const Vec3& parent) const;  // R^T * v: parent -> local
};

}  // namespace tools
