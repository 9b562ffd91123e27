// The concrete obstacle kinds of a site (docs/site-format.md): posed boxes
// and cylinders, triangle meshes (solids and sheets), ESRI heightfields, XYZ point clouds and
// the paper's three stencils (method §4). Each answers exact distance
// queries; the map generator (site_map.cpp) only sees tools::site::Obstacle.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tools/site/geometry.hpp"
#include "tools/site/site.hpp"

namespace tools::site {

// A regular grid of heights: ESRI ASCII order (north row first), sample
// (col, row_from_south) at (x0 + col * cell, y0 + row_from_south * cell).
struct HeightGrid {
  std::vector<double> heights;
  std::size_t cols = 0, rows = 0;
  double x0 = 0, y0 = 0, cell = 0;

  double Sample(std::size_t col, std::size_t row_from_south) const {
    return heights[(rows - 1 - row_from_south) * cols + col];
  }
  // Triangulated surface through the samples (each cell split along its
  // south-west to north-east diagonal), clamped to the edge outside.
  double Height(double x, double y) const;
  double MinHeight() const;
  double MaxHeight() const;
  double XMax() const { return x0 + static_cast<double>(cols - 1) * cell; }
  double YMax() const { return y0 + static_cast<double>(rows - 1) * cell; }
};

std::unique_ptr<Obstacle> MakeBox(const Pose& pose, const Vec3& size_m);
std::unique_ptr<Obstacle> MakeCylinder(const Pose& pose, double radius_m, double length_m);
// `world_mesh` must be closed (mesh::RequireClosed); vertices in world frame.
std::unique_ptr<Obstacle> MakeMesh(const mesh::Mesh& world_mesh);

// A repaired mesh (mesh_repair.hpp) in world frame. solid: surface + caps
// must be closed; the solid is where their winding number is >= 0.5 in
// magnitude, grown by shift_m. Not solid: the points within thickness_m / 2
// + shift_m of the surface. Slivers are obstacle points either way.
struct MeshShape {
  std::vector<mesh::Triangle> surface, caps, slivers;
  std::string source;  // the file, for messages
  std::string report;  // what the repair did (RepairReport::Summary)
  bool solid = true;
  double thickness_m = 0;
  double shift_m = 0;  // the weld's largest vertex move
};
std::unique_ptr<Obstacle> MakeMeshShape(const MeshShape& shape);
// Solid from bottom_z up to the surface over the grid's footprint.
std::unique_ptr<Obstacle> MakeHeightfield(HeightGrid grid, double bottom_z_m);
// Balls of radius_m (may be 0) around each point.
std::unique_ptr<Obstacle> MakePointCloud(std::vector<Vec3> points, double radius_m);

struct CornerParams {
  double length_m = 4;     // floor O1 from the wall towards the machine (local -x)
  double width_m = 4;      // along local y, centred
  double depth_m = 1.5;    // floor O1 at local z = -depth
  double height_m = 0;     // wall O2 top at local z = height
  double thickness_m = 1;  // of the solid beyond each surface
};
struct TrenchParams {
  double length_m = 4;   // along local +x from the origin
  double width_m = 1.5;  // between the walls' inner faces, centred on local y = 0
  double depth_m = 1.5;  // floor at local z = -depth
  double height_m = 0;   // wall tops at local z = height
  double thickness_m = 1;
};
struct WaveParams {
  double length_m = 4;   // along local +x from the origin
  double width_m = 3;    // along local y, centred
  double depth_m = 1.5;  // mean floor at local z = -depth
  double amplitude_m = 0.3;
  double wavelength_m = 2;
  double phase_rad = 0;    // floor z = -depth + amplitude * sin(2 pi x / wavelength + phase)
  double thickness_m = 1;  // below the lowest trough
};

std::unique_ptr<Obstacle> MakeCorner(const Pose& pose, const CornerParams& p);
std::unique_ptr<Obstacle> MakeTrench(const Pose& pose, const TrenchParams& p);
std::unique_ptr<Obstacle> MakeWave(const Pose& pose, const WaveParams& p);

// A TIN design surface (LandXML): vertices in the site frame, faces as
// vertex indices. The solid is the union over faces of the prism from
// `thickness_m` below the lowest vertex up to the face; a stencil, whose
// dig volume lies between the surface and the soil over its footprint.
struct Tin {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;
};
std::unique_ptr<Obstacle> MakeDesignSurface(const Tin& tin, double thickness_m);

// Buried utilities: each polyline swept by a ball of its radius (a union of
// capsules).
struct PipeRun {
  std::vector<Vec3> points;  // at least 2
  double radius_m = 0.1;
};
std::unique_ptr<Obstacle> MakePipe(std::vector<PipeRun> runs);

// The wave stencil's distance is a lower bound, within twice this of the
// exact distance (the chord sag of its polyline, subtracted once to stay
// below the curve); every other kind is exact.
double WaveSagBoundM(const WaveParams& p);

}  // namespace tools::site
