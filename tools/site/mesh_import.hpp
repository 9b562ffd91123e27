// Triangle meshes from the files sites really have: STL through the strict
// reader of tools/common (located errors), every other format assimp reads
// (OBJ, PLY, glTF/GLB, DXF, 3DS, FBX, COLLADA, ...) through assimp.
#pragma once

#include <string>

#include "tools/common/mesh_types.hpp"

namespace tools::site {

// Which file axis points up in the world (z up): kAuto takes y for glTF/GLB
// (their specification says y up) and for DXF, 3DS and COLLADA (assimp's
// readers turn their z up, or COLLADA's declared up axis, into y up), z for
// everything else (OBJ, PLY, STL, FBX, ...: read as written).
enum class UpAxis { kAuto, kZ, kY };

struct MeshImportOptions {
  double scale = 1.0;  // file units to metres
  // A file in survey coordinates: the site frame's origin (world axes, z up),
  // subtracted in double precision after the scale, before the range check.
  Vec3 survey_origin_m{0, 0, 0};
  UpAxis up = UpAxis::kAuto;
  double max_triangles = 2e7;   // refuse more (before repair); the repair indexes vertices in 32 bits
  double max_file_bytes = 2e9;  // refuse a bigger file before reading it
};

// Throws ToolError naming the file and the place in it (line, triangle or
// byte offset for STL; assimp's message, or the mesh and vertex or face
// index, for the rest) for an unreadable, empty, malformed or truncated
// file, non-finite or out-of-range coordinates (±kMaxVertexCoordM once
// scaled), or faces that are not triangles after triangulation. Point and
// line primitives carry no surface and are skipped. assimp keeps 32-bit
// floats, so the mesh's coordinate_error_m includes their rounding.
mesh::Mesh LoadMeshFile(const std::string& path, const MeshImportOptions& options);

// True when the file goes through assimp (anything but .stl).
bool ImportsThroughAssimp(const std::string& path);

}  // namespace tools::site
