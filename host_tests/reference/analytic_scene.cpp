#include "host_tests/reference/analytic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ref {

double Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double Norm(const Vec3& v) { return std::sqrt(Dot(v, v)); }
Vec3 Normalised(const Vec3& v) { return (1.0 / Norm(v)) * v; }

Scene& Scene::Add(const HalfSpace& h) {
  half_spaces_.push_back(h);
  return *this;
}
Scene& Scene::Add(const Box& b) {
  boxes_.push_back(b);
  return *this;
}
Scene& Scene::Add(const Ball& b) {
  balls_.push_back(b);
  return *this;
}

double DistanceUm(const HalfSpace& h, const Vec3& p) { return std::max(0.0, h.offset_um - Dot(h.normal, p)); }

double DistanceUm(const Box& b, const Vec3& p) {
  const double dx = std::max({b.min_um.x - p.x, 0.0, p.x - b.max_um.x});
  const double dy = std::max({b.min_um.y - p.y, 0.0, p.y - b.max_um.y});
  const double dz = std::max({b.min_um.z - p.z, 0.0, p.z - b.max_um.z});
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

double DistanceUm(const Ball& b, const Vec3& p) { return std::max(0.0, Norm(p - b.centre_um) - b.radius_um); }

double Scene::DistanceUm(const Vec3& p) const {
  double d = kInf;
  for (const auto& h : half_spaces_) d = std::min(d, ref::DistanceUm(h, p));
  for (const auto& b : boxes_) d = std::min(d, ref::DistanceUm(b, p));
  for (const auto& b : balls_) d = std::min(d, ref::DistanceUm(b, p));
  return d;
}

Vec3 VoxelCentreUm(const core::VoxelGridGeometry& g, std::int64_t i, std::int64_t j, std::int64_t k) {
  const std::int64_t half = g.voxel_um / 2;
  return {static_cast<double>(g.origin_um.x + i * g.voxel_um + half),
          static_cast<double>(g.origin_um.y + j * g.voxel_um + half),
          static_cast<double>(g.origin_um.z + k * g.voxel_um + half)};
}

std::uint8_t QuantiseCode(double distance_um, std::int32_t step_um) {
  if (!(distance_um > 0)) return 0;
  double q = std::floor(distance_um / static_cast<double>(step_um));
  if (q >= 255) return 255;
  if (q > 0 && q * step_um > distance_um) q -= 1;  // the division rounded up across an integer
  return static_cast<std::uint8_t>(q);
}

std::vector<std::uint8_t> BuildCodes(const Scene& scene, const core::VoxelGridGeometry& g) {
  std::vector<std::uint8_t> codes(std::size_t{g.nx} * g.ny * g.nz);
  std::size_t n = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        codes[n++] = QuantiseCode(scene.DistanceUm(VoxelCentreUm(g, i, j, k)), g.code_step_um);
  return codes;
}

core::VoxelMapView OwnedMap::View() const {
  const core::Result<core::VoxelMapView> r = core::VoxelMapView::Create(geometry, codes.data(), codes.size());
  if (!r.ok()) throw std::runtime_error(std::string("test map rejected: ") + core::StatusName(r.status()));
  return r.value();
}

OwnedMap BuildMap(const Scene& scene, const core::VoxelGridGeometry& g) { return {g, BuildCodes(scene, g)}; }

}  // namespace ref
