// Site description (JSON, docs/site-format.md) -> exact obstacle geometry and
// the voxel distance map of method §2. Owned by the table tools; the
// simulator and the benchmarks read sites through this header too.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/clearance/utility_clearance.hpp"
#include "core/map/voxel_map.hpp"
#include "tools/common/brick_data.hpp"
#include "tools/common/mesh.hpp"
#include "tools/common/vec3.hpp"
#include "tools/site/pose.hpp"
#include "tools/site/site_frame.hpp"

namespace tools::site {

struct Grid {
  Vec3 origin_m;               // min corner of the mapped box
  Vec3 extent_m;               // size of the mapped box (rounded up to whole voxels)
  double voxel_m = 0.15;       // ρ
  double code_step_m = 0.016;  // δ: 255 codes saturate at 4.08 m
  // Fine bricks (core/map/brick_grid.hpp): ρ_f = ρ / n, 0 for none; their
  // code step δ_f; the band around stencils that gets them by default.
  double fine_voxel_m = 0.025;
  double fine_code_step_m = 0.002;
  double fine_band_m = 0.7;
};

inline constexpr double kDefaultFineBandM = 0.7;
// The largest ρ / n <= 2.5 cm with n in 2..16, or 0 when ρ / 2 is already
// finer than that (no bricks by default).
double DefaultFineVoxelM(double voxel_m);

// The integer geometry the image stores: origin, ρ and δ rounded to µm,
// n = ceil(extent / ρ) voxels per axis. Throws ToolError when it does not fit
// the core's limits (u16 dims, ±2000 m).
core::VoxelGridGeometry GridGeometry(const Grid& grid, const std::string& file_for_errors = "");

// Voxel centre in metres, exactly as core::VoxelMapView::CentreOf places it
// (origin + i * ρ + floor(ρ / 2), in µm).
Vec3 VoxelCentre(const core::VoxelGridGeometry& g, std::int64_t i, std::int64_t j, std::int64_t k);

enum class ObstacleKind {
  kBox,
  kCylinder,
  kMesh,
  kHeightfield,
  kPointCloud,
  kCorner,
  kTrench,
  kWave,
  kDesignSurface,  // a stencil: the solid below a TIN design surface
  kPipe,           // buried utilities: capsules along polylines
};
const char* ObstacleKindName(ObstacleKind kind);

// An analytic solid that an obstacle is made of, for peers that have such
// primitives (the FCL benchmark). Box: full edge lengths in size_m, centred
// on the pose. Cylinder: size_m = (radius, radius, length), axis = local z,
// centred on the pose.
struct Primitive {
  enum class Shape { kBox, kCylinder };
  Shape shape = Shape::kBox;
  Pose pose;
  Vec3 size_m;
};

struct Soil;

// A segment a-b swept by a ball: one segment of a buried utility.
struct CapsuleM {
  Vec3 a, b;
  double radius_m = 0;
};

// Result of one geometric query of an obstacle (see Obstacle::Query).
struct Probe {
  double distance_m = 0;  // min(exact distance to the solid, cap); 0 inside
  double depth_m = 0;     // a lower bound on the distance to the outside; 0 outside
};

// One obstacle's exact geometry. Implementations: box, cylinder, mesh,
// heightfield, point cloud, and the three stencils (method §4).
class Obstacle {
 public:
  virtual ~Obstacle() = default;
  virtual ObstacleKind Kind() const = 0;
  const std::string& name() const { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }
  virtual std::string Describe() const = 0;

  // The one query the map generator needs. distance_m is min(exact
  // Euclidean distance from p to the solid, cap_m) and never more: exact
  // for every kind but the wave stencil, whose value is a lower bound within
  // 2 * WaveSagBoundM (< 0.5 mm). Queries stop early once the distance is
  // known to be >= cap_m.
  virtual Probe Query(const Vec3& p, double cap_m) const = 0;
  // A lower bound on the distance from any point of the world-aligned cube
  // centre ± half_m to the solid, min cap_m (>= 0), or -1 when the centre lies
  // inside the solid: what a fine code stores. The default follows from the
  // distance being 1-Lipschitz, Query(centre) - √3 half_m; kinds that know
  // their shape override it with the cube-to-solid gap, which gains up to
  // (√3 - 1) half_m where a face is axis-aligned.
  virtual double CubeDistanceBelow(const Vec3& centre, double half_m, double cap_m) const;
  // Exact Euclidean distance from p to the obstacle's solid (0 inside).
  double Distance(const Vec3& p) const { return Query(p, std::numeric_limits<double>::infinity()).distance_m; }
  virtual bool Inside(const Vec3& p) const = 0;
  // The same answer by a method that shares nothing with Query's sign, for
  // the generator's re-check (a mesh sums solid angles instead of casting
  // rays), and its cost in triangle visits a call.
  virtual bool InsideIndependent(const Vec3& p) const { return Inside(p); }
  virtual std::size_t InsideIndependentCost() const { return 1; }
  virtual mesh::Aabb Bounds() const = 0;
  // A triangulation of the surface (for pictures and for the FCL benchmark
  // peer). Closed for every kind but the point cloud (small octahedra).
  virtual std::vector<mesh::Triangle> Triangulate() const = 0;
  // The analytic pieces, when the obstacle is a union of boxes/cylinders;
  // empty otherwise (use Triangulate()).
  virtual std::vector<Primitive> Primitives() const { return {}; }
  // Buried utilities (pipes) only: their capsules, which the table image
  // keeps exactly instead of in the voxel map (Site::utilities).
  virtual std::vector<CapsuleM> Capsules() const { return {}; }

  virtual bool IsStencil() const { return false; }

  // The band around this obstacle that gets fine bricks, in metres; < 0: the
  // default (the grid's fine_band for a stencil, none otherwise).
  double fine_band_m() const { return fine_band_m_; }
  void set_fine_band_m(double band_m) { fine_band_m_ = band_m; }
  // Stencils only: is p inside the volume the stencil asks to dig (between
  // the stencil's surfaces and the initial soil surface, over its footprint)?
  virtual bool InDigVolume(const Vec3& /*p*/, const Soil& /*soil*/) const { return false; }
  // Stencils only: a world box around the dig volume (below the soil).
  virtual mesh::Aabb DigBounds(const Soil& /*soil*/) const { return {}; }

 private:
  std::string name_;
  double fine_band_m_ = -1;
};

// The soil the bucket cuts: a heightfield of the initial ground surface.
struct Soil {
  double surface_z_m = 0;  // flat ground unless a grid is given
  // Optional .asc grid (row-major, north row first as in ESRI ASCII).
  std::vector<double> heights_m;
  std::size_t cols = 0, rows = 0;
  double x0_m = 0, y0_m = 0, cell_m = 0;  // centre of the south-west sample; spacing
  // Flat: surface_z_m. Grid: the triangulated surface through the samples
  // (each cell split along its south-west to north-east diagonal), clamped
  // to the edge values outside the grid.
  double SurfaceZ(double x, double y) const;
};

struct Site {
  std::string name;
  std::string path;
  std::uint32_t site_id = 0;  // Fnv1a32 of the canonical JSON dump and every referenced file
  Grid grid;
  Vec3 machine_position_m;  // where the excavator's base frame stands
  double machine_heading_rad = 0;
  double suggested_k_m = 0.1;    // default minimum clearance for this site
  bool has_suggested_k = false;  // false: the machine's default applies
  SiteFrame frame;               // survey origin and CRS; not given: files are in the local frame
  Soil soil;
  std::vector<std::unique_ptr<Obstacle>> obstacles;  // in the voxel map
  // Buried utilities (pipes): not in the voxel map. The image keeps their
  // capsules, which the controller checks exactly, sticky for every link.
  std::vector<std::unique_ptr<Obstacle>> utilities;
  // What the loader did with imperfect data (NODATA filled, the CRS a file
  // had), one line each, for the tools to show the user.
  std::vector<std::string> data_notes;
  // Working memory the data files' contents hold once loaded (grid_files.hpp
  // costs); it counts against the map's memory budget.
  double data_bytes = 0;

  double Distance(const Vec3& p) const;         // min over obstacles (the map's); +inf without any
  double UtilityDistance(const Vec3& p) const;  // min over utilities; +inf without any
  // Every obstacle and utility: what the machine must not hit, for exact
  // checks and pictures.
  std::vector<const Obstacle*> AllObstacles() const;
  // min(Distance(p), cap_m), bit for bit below the cap (to within a few
  // rounding steps of it the value may sit just under cap_m): each obstacle
  // stops once it is known to be no nearer, so a small cap is cheap.
  double DistanceBelow(const Vec3& p, double cap_m) const;
  // min over the obstacles of Obstacle::CubeDistanceBelow: -1 when the
  // centre is inside any of them.
  double CubeDistanceBelow(const Vec3& centre, double half_m, double cap_m) const;
  // Some obstacle's depth bound at p is at least r_m: every point within r_m
  // of p is inside a solid (distance 0).
  bool SolidAround(const Vec3& p, double r_m) const;
  bool InsideAnyObstacle(const Vec3& p) const;
  bool InsideStencilSolid(const Vec3& p) const;
  bool InDigVolume(const Vec3& p) const;  // any stencil's dig volume
  mesh::Aabb DigBounds() const;           // union of the stencils' dig boxes
};

// The utilities' capsules in µm for the table image, each never smaller than
// the one given. Throws ToolError naming the pipe and segment for an end
// beyond ±268 m of the local origin (the controller's range).
std::vector<core::CapsuleUm> UtilityCapsulesUm(const Site& site);

inline constexpr double kDefaultMemoryBudgetBytes = 2.0e9;

// Throws ToolError naming file and key on bad input. The data files may take
// at most memory_budget_bytes (the same budget the map then shares).
Site LoadSite(const std::string& path, double memory_budget_bytes = kDefaultMemoryBudgetBytes);
// The same from text; relative file names resolve against base_dir.
Site ParseSite(const std::string& json_text, const std::string& path_for_errors, const std::string& base_dir,
               double memory_budget_bytes = kDefaultMemoryBudgetBytes);

struct MapOptions {
  double memory_budget_bytes = kDefaultMemoryBudgetBytes;  // map and data files; refuse what would not fit
  bool progress = false;                                   // progress lines on stderr for steps > 1 s
  // Voxels whose EDT lower bound is below this get exact distances to the
  // primitives; < 0: every voxel that is not saturated (the default).
  double refine_band_m = -1;
  unsigned threads = 0;              // 0: std::thread::hardware_concurrency()
  std::size_t slack_samples = 4096;  // random voxels re-checked against Site::Distance
  std::uint32_t seed = 1;
  double voxel_override_m = 0;  // > 0: use this ρ instead of the file's (benchmarks)
};

struct SiteMap {
  core::VoxelGridGeometry geometry{};
  std::vector<std::uint8_t> codes;  // x fastest
  double worst_slack_m = 0;         // max over checked voxels of (min(exact, 255 δ) - code * δ)
  std::size_t slack_checked = 0;    // voxels whose slack was measured
  std::size_t occupied_voxels = 0;  // conservatively rasterised (padded grid)
  std::size_t refined_voxels = 0;   // voxels given exact distances
  std::size_t padded_voxels = 0;    // EDT grid incl. padding for obstacles beyond the map
  double raster_seconds = 0;
  double edt_seconds = 0;
  double refine_seconds = 0;
  double total_seconds = 0;
  std::size_t peak_bytes = 0;       // working memory the generation used
  BrickData bricks;                 // fine bricks near the surfaces that ask for them
  double fine_worst_slack_m = 0;    // max over fine voxels of (min(exact, 255 δ_f) - code * δ_f)
  std::size_t fine_candidates = 0;  // coarse voxels within a band (before dropping solid ones)
  std::size_t brick_voxels = 0;     // coarse voxels with a brick (bricks.BrickCount() distinct ones)
  double bricks_seconds = 0;
};

// Working memory GenerateSiteMap would need for this site at voxel_m, its
// data files included.
double EstimateMapBytes(const Site& site, double voxel_m);

// Voxelises conservatively, runs the exact EDT, refines near surfaces with
// exact distances and quantises with floor. Guarantees code * δ <= exact
// distance from each voxel centre to the obstacles' true surfaces. Throws
// ToolError (key grid.voxel) when the grid would exceed the memory budget,
// saying how much it needs and which ρ would fit.
SiteMap GenerateSiteMap(const Site& site, const MapOptions& options);

}  // namespace tools::site
