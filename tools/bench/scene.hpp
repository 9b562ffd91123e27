// The scene every benchmark runs on, ours and the peer's (FCL) alike: one
// table image (voxel map + sphere model + kinematics) and the same obstacles
// as exact solids. Two sources: the reference site and machine through the
// table tools' libraries, or a synthetic corner of the paper's size when
// those are not built (or for a quick smoke run).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/cycle/cycle_types.hpp"
#include "core/fixed/rotation.hpp"
#include "core/tables/tables_view.hpp"
#include "tools/common/mesh.hpp"
#include "tools/common/vec3.hpp"

namespace tools::bench {

// One obstacle solid as the peer sees it: an oriented box (world =
// rotation * local + translation, full edge lengths) or a closed triangle
// mesh in world coordinates.
struct PeerSolid {
  enum class Shape { kBox, kCylinder, kMesh };
  std::string name;
  Shape shape = Shape::kBox;
  double rotation[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Vec3 translation_m;
  Vec3 size_m;  // box: edges; cylinder: (radius, radius, length along local z)
  std::vector<mesh::Triangle> triangles;
};

// How long the voxel map took to build, if this run built it.
struct MapTiming {
  bool measured = false;
  std::string method;  // what was timed
  double raster_s = 0;
  double edt_s = 0;
  double refine_s = 0;
  double total_s = 0;
  std::size_t refined_voxels = 0;
  double worst_slack_m = 0;
};

struct Scene {
  std::string name;
  std::string description;
  std::vector<std::uint32_t> storage;  // the image, 4-byte aligned
  std::size_t image_bytes = 0;
  core::TablesView tables{};
  std::vector<PeerSolid> solids;       // boxes/cylinders where the site has them, meshes otherwise
  std::vector<PeerSolid> mesh_solids;  // every obstacle as its triangulation
  double k_m = 0.1;                    // the site's minimum clearance
  MapTiming map_timing;
  // Reference scenes only: how to rebuild the map (table-generation benchmark).
  std::string site_path;
  std::string machine_path;
  double voxel_override_m = 0;

  std::size_t voxel_count() const { return tables.map.voxel_count(); }
  std::uint32_t sphere_count() const { return tables.model.TotalSpheres(); }
};

// A corner stencil (floor + wall), a building behind the wall and a spoil
// heap behind the machine, all boxes, in a 20 x 20 x 14 m map at voxel_m
// (0.15: 134 x 134 x 94 = 1.69e6 voxels, the paper's), with a synthetic
// 957-sphere excavator of the reference proportions. Codes are exact box
// distances at the voxel centres, floored to δ.
Scene BuildSyntheticScene(double voxel_m = 0.15);

// True when this build links the site and machine libraries.
bool HaveReferenceTools();

// The reference site and machine through tools/site and tools/machine, the
// image built as the tables tool builds it. voxel_override_m > 0 coarsens the
// map (smoke runs); an empty machine_path takes the synthetic excavator. Throws
// ToolError (also when !HaveReferenceTools()).
Scene BuildReferenceScene(const std::string& site_path, const std::string& machine_path, double voxel_override_m = 0);

// A scene from a table image file alone (no peer solids): what the
// instruction-count driver runs on. machine id is not checked.
Scene LoadImageScene(const std::string& image_path);

// The image bytes of a scene, for LoadImageScene.
std::vector<std::uint8_t> ImageBytes(const Scene& scene);

// Times the site library's map generation once (reference scenes only);
// returns false for a synthetic scene.
bool TimeMapGeneration(const Scene& scene, MapTiming& out);

// The same meshes with every triangle split (4-way, at edge midpoints) until
// no edge is longer than max_edge_m: what a surveyed or CAD model of the same
// site looks like at the map's resolution. The surface is unchanged.
std::vector<PeerSolid> RefineMeshes(const std::vector<PeerSolid>& meshes, double max_edge_m);

// A sphere placed in the world, in metres, from the fixed-point FK: the same
// centres the core evaluates.
struct WorldSphere {
  Vec3 centre_m;
  double radius_m = 0;
  std::uint32_t link = 0;
};

std::vector<WorldSphere> PlaceSpheres(const core::TablesView& tables, const core::JointAngles& q);

double DegreesOf(core::BinaryAngle a);
core::BinaryAngle AngleDeg(double degrees);

}  // namespace tools::bench
