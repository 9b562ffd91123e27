// Site description (JSON, docs/site-format.md) -> exact obstacle geometry and
// the voxel distance map of method §2. Owned by the table tools; the
// simulator and the benchmarks read sites through this header too.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/map/voxel_map.hpp"
#include "tools/common/mesh.hpp"
#include "tools/common/vec3.hpp"

namespace tools::site {

struct Grid {
  Vec3 origin_m;        // min corner of the mapped box
  Vec3 extent_m;        // size of the mapped box
  double voxel_m = 0.15;       // ρ
  double code_step_m = 0.016;  // δ
};

// One obstacle's exact geometry. Implementations: box, cylinder, mesh,
// heightfield, point cloud, and the three stencils.
class Obstacle {
 public:
  virtual ~Obstacle() = default;
  virtual std::string Describe() const = 0;
  // Exact Euclidean distance from p to the obstacle's solid (0 inside).
  virtual double Distance(const Vec3& p) const = 0;
  virtual bool Inside(const Vec3& p) const = 0;
  virtual mesh::Aabb Bounds() const = 0;
  // A closed or open triangulation of the surface (for pictures and for the
  // FCL benchmark peer).
  virtual std::vector<mesh::Triangle> Triangulate() const = 0;
  virtual bool IsStencil() const { return false; }
  // Stencils only: is p inside the volume the stencil asks to dig?
  virtual bool InDigVolume(const Vec3& /*p*/) const { return false; }
};

// The soil the bucket cuts: a heightfield of the initial ground surface.
struct Soil {
  double surface_z_m = 0;  // flat ground unless a grid is given
  // Optional .asc grid (row-major, north row first as in ESRI ASCII).
  std::vector<double> heights_m;
  std::size_t cols = 0, rows = 0;
  double x0_m = 0, y0_m = 0, cell_m = 0;
  double SurfaceZ(double x, double y) const;
};

struct Site {
  std::string name;
  std::string path;
  std::uint32_t site_id = 0;  // Fnv1a32 of the canonical JSON dump
  Grid grid;
  Vec3 machine_position_m;     // where the excavator's base frame stands
  double machine_heading_rad = 0;
  double suggested_k_m = 0.1;  // default minimum clearance for this site
  Soil soil;
  std::vector<std::unique_ptr<Obstacle>> obstacles;

  double Distance(const Vec3& p) const;   // min over obstacles
  bool InsideAnyObstacle(const Vec3& p) const;
  bool InsideStencilSolid(const Vec3& p) const;
  bool InDigVolume(const Vec3& p) const;  // any stencil's dig volume
};

// Throws ToolError naming file and key on bad input.
Site LoadSite(const std::string& path);

struct MapOptions {
  double memory_budget_bytes = 2.0e9;  // refuse grids that would not fit
  bool progress = false;               // progress lines on stderr
};

struct SiteMap {
  core::VoxelGridGeometry geometry{};
  std::vector<std::uint8_t> codes;  // x fastest
  double worst_slack_m = 0;         // max over checked voxels of (exact distance - code * δ)
  double edt_seconds = 0;
  double total_seconds = 0;
  std::size_t peak_bytes = 0;       // working memory the generation used
};

// Voxelises conservatively, runs the exact EDT, refines near surfaces with
// exact distances and quantises with floor. Guarantees code * δ <= exact
// distance from each voxel centre to the obstacles' true surfaces.
SiteMap GenerateSiteMap(const Site& site, const MapOptions& options);

}  // namespace tools::site
