// The Site's own queries over its obstacles, the integer grid geometry the
// image stores, and the obstacle kinds' names.
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/fixed/length.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/geometry.hpp"
#include "tools/site/site.hpp"

namespace tools::site {

const char* ObstacleKindName(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::kBox: return "box";
    case ObstacleKind::kCylinder: return "cylinder";
    case ObstacleKind::kMesh: return "mesh";
    case ObstacleKind::kHeightfield: return "heightfield";
    case ObstacleKind::kPointCloud: return "point_cloud";
    case ObstacleKind::kCorner: return "corner";
    case ObstacleKind::kTrench: return "trench";
    case ObstacleKind::kWave: return "wave";
    case ObstacleKind::kDesignSurface: return "design_surface";
    case ObstacleKind::kPipe: return "pipe";
  }
  return "unknown";
}

core::VoxelGridGeometry GridGeometry(const Grid& grid, const std::string& file) {
  core::VoxelGridGeometry g{};
  const double rho_um = std::round(grid.voxel_m * 1e6);
  const double delta_um = std::round(grid.code_step_m * 1e6);
  if (!(rho_um >= core::kMinVoxelUm && rho_um <= core::kMaxVoxelUm)) {
    throw ToolError(file, "grid.voxel",
                    "out of range: expected ρ in [0.001, 10] m, found " + std::to_string(grid.voxel_m));
  }
  if (!(delta_um >= core::kMinCodeStepUm && delta_um <= core::kMaxCodeStepUm)) {
    throw ToolError(file, "grid.code_step",
                    "out of range: expected δ in [0.0001, 1] m, found " + std::to_string(grid.code_step_m));
  }
  g.voxel_um = static_cast<std::int32_t>(rho_um);
  g.code_step_um = static_cast<std::int32_t>(delta_um);
  const double o[3] = {grid.origin_m.x, grid.origin_m.y, grid.origin_m.z};
  const double e[3] = {grid.extent_m.x, grid.extent_m.y, grid.extent_m.z};
  std::int32_t origin_um[3];
  std::uint16_t n[3];
  for (int a = 0; a < 3; ++a) {
    const double cells = std::ceil(e[a] * 1e6 / rho_um - 1e-9);
    if (!(cells >= 1 && cells <= 65535)) {
      throw ToolError(file, "grid.extent",
                      "extent " + std::to_string(e[a]) + " m at ρ = " + std::to_string(rho_um * 1e-6) + " m gives " +
                          std::to_string(cells) + " voxels along " + "xyz"[a] + "; the image holds 1 to 65535");
    }
    n[a] = static_cast<std::uint16_t>(cells);
    const double lo = std::round(o[a] * 1e6);
    const double hi = lo + cells * rho_um;
    if (!(lo >= -static_cast<double>(core::kMaxMapExtentUm) && hi <= static_cast<double>(core::kMaxMapExtentUm))) {
      throw ToolError(file, "grid.origin", "the map must lie within ±2000 m of the world origin");
    }
    origin_um[a] = static_cast<std::int32_t>(lo);
  }
  g.nx = n[0];
  g.ny = n[1];
  g.nz = n[2];
  g.origin_um = {origin_um[0], origin_um[1], origin_um[2]};
  return g;
}

Vec3 VoxelCentre(const core::VoxelGridGeometry& g, std::int64_t i, std::int64_t j, std::int64_t k) {
  const std::int64_t half = g.voxel_um / 2;
  return {static_cast<double>(g.origin_um.x + i * g.voxel_um + half) * 1e-6,
          static_cast<double>(g.origin_um.y + j * g.voxel_um + half) * 1e-6,
          static_cast<double>(g.origin_um.z + k * g.voxel_um + half) * 1e-6};
}

double Site::Distance(const Vec3& p) const { return DistanceBelow(p, std::numeric_limits<double>::infinity()); }

double Site::DistanceBelow(const Vec3& p, double cap_m) const {
  double best = cap_m;
  for (const auto& o : obstacles) best = std::min(best, o->Query(p, best).distance_m);
  return best;
}

double Site::CubeDistanceBelow(const Vec3& centre, double half_m, double cap_m) const {
  double best = cap_m;
  for (const auto& o : obstacles) {
    best = std::min(best, o->CubeDistanceBelow(centre, half_m, best));
    if (best < 0) break;  // the centre is inside a solid; and no cap below 0 is passed on
  }
  return best;
}

double Obstacle::CubeDistanceBelow(const Vec3& centre, double half_m, double cap_m) const {
  const double reach = std::sqrt(3.0) * half_m;
  const double d = Query(centre, cap_m + reach).distance_m;
  return d > 0 ? std::clamp(d - reach, 0.0, cap_m) : -1.0;
}

double Site::UtilityDistance(const Vec3& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& o : utilities) best = std::min(best, o->Query(p, best).distance_m);
  return best;
}

std::vector<const Obstacle*> Site::AllObstacles() const {
  std::vector<const Obstacle*> all;
  for (const auto& o : obstacles) all.push_back(o.get());
  for (const auto& o : utilities) all.push_back(o.get());
  return all;
}

namespace {
std::int32_t RoundToUm(double m) { return static_cast<std::int32_t>(std::llround(m * 1e6)); }
std::int32_t CeilToUm(double m) { return static_cast<std::int32_t>(std::ceil(m * 1e6)); }
}  // namespace

// The ends rounded to the nearest µm move by at most √3/2 µm, which the
// radius, rounded up, grows by 1 µm to cover.
std::vector<core::CapsuleUm> UtilityCapsulesUm(const Site& site) {
  constexpr double kLimitM = core::kMaxUtilityCoordUm * 1e-6;
  std::vector<core::CapsuleUm> out;
  for (const auto& u : site.utilities) {
    const std::vector<CapsuleM> capsules = u->Capsules();
    for (std::size_t i = 0; i < capsules.size(); ++i) {
      const CapsuleM& c = capsules[i];
      for (const Vec3& v : {c.a, c.b}) {
        if (!(std::fabs(v.x) <= kLimitM && std::fabs(v.y) <= kLimitM && std::fabs(v.z) <= kLimitM)) {
          throw ToolError(site.path, "pipe \"" + u->name() + "\" segment " + std::to_string(i),
                          "an end lies beyond 268 m of the site's local origin; the controller keeps pipes "
                          "within +-268 m (move the site frame's origin nearer)");
        }
      }
      out.push_back({{RoundToUm(c.a.x), RoundToUm(c.a.y), RoundToUm(c.a.z)},
                     {RoundToUm(c.b.x), RoundToUm(c.b.y), RoundToUm(c.b.z)},
                     CeilToUm(c.radius_m) + 1});
    }
  }
  return out;
}

bool Site::SolidAround(const Vec3& p, double r_m) const {
  // A cap above r_m: a depth bound of at least r_m is never cut below it.
  return std::any_of(obstacles.begin(), obstacles.end(),
                     [&](const auto& o) { return o->Query(p, 2 * r_m + 1e-6).depth_m >= r_m; });
}

bool Site::InsideAnyObstacle(const Vec3& p) const {
  return std::any_of(obstacles.begin(), obstacles.end(), [&p](const auto& o) { return o->Inside(p); });
}

bool Site::InsideStencilSolid(const Vec3& p) const {
  return std::any_of(obstacles.begin(), obstacles.end(),
                     [&p](const auto& o) { return o->IsStencil() && o->Inside(p); });
}

bool Site::InDigVolume(const Vec3& p) const {
  return std::any_of(obstacles.begin(), obstacles.end(),
                     [&](const auto& o) { return o->IsStencil() && o->InDigVolume(p, soil); });
}

mesh::Aabb Site::DigBounds() const {
  mesh::Aabb b = geo::EmptyAabb();
  for (const auto& o : obstacles) {
    if (o->IsStencil()) geo::Grow(b, o->DigBounds(soil));
  }
  return b;
}

}  // namespace tools::site
