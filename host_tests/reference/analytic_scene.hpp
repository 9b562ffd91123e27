// Analytic obstacles with exact Euclidean distances, and voxel maps built
// from them to the VoxelMapView contract (core/map/voxel_map.hpp): the code
// of voxel v is floor(d(centre of v) / δ), saturated at 255, where the centre
// is origin + i * ρ + floor(ρ / 2) on each axis. Host tests only: double
// precision, STL, exceptions.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "core/map/voxel_map.hpp"

namespace ref {

// A point or vector in micrometres, in double.
struct Vec3 {
  double x = 0;
  double y = 0;
  double z = 0;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, const Vec3& v) { return {s * v.x, s * v.y, s * v.z}; }
double Dot(const Vec3& a, const Vec3& b);
double Norm(const Vec3& v);
Vec3 Normalised(const Vec3& v);
inline Vec3 ToRef(const core::Vec3Um& v) {
  return {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)};
}

// Solid where Dot(normal, p) >= offset_um. normal must be a unit vector.
struct HalfSpace {
  Vec3 normal;
  double offset_um = 0;
};

// Solid axis-aligned box [min, max].
struct Box {
  Vec3 min_um;
  Vec3 max_um;
};

// Solid ball.
struct Ball {
  Vec3 centre_um;
  double radius_um = 0;
};

// A union of solids. DistanceUm is the exact Euclidean distance from p to
// the union (0 inside it, +infinity for an empty scene).
class Scene {
 public:
  Scene& Add(const HalfSpace& h);
  Scene& Add(const Box& b);
  Scene& Add(const Ball& b);

  double DistanceUm(const Vec3& p) const;

 private:
  std::vector<HalfSpace> half_spaces_;
  std::vector<Box> boxes_;
  std::vector<Ball> balls_;
};

double DistanceUm(const HalfSpace& h, const Vec3& p);
double DistanceUm(const Box& b, const Vec3& p);
double DistanceUm(const Ball& b, const Vec3& p);

// The documented voxel centre: origin + i * ρ + floor(ρ / 2), per axis.
Vec3 VoxelCentreUm(const core::VoxelGridGeometry& g, std::int64_t i, std::int64_t j, std::int64_t k);

// floor(d / δ), saturated at 255, with code * δ <= d checked in double (so
// exact multiples of δ keep their code: 15 cm at δ = 1 cm is code 15). d
// itself carries the double rounding of the scene, ~1e-9 µm.
std::uint8_t QuantiseCode(double distance_um, std::int32_t step_um);

// Codes of every voxel, x fastest, from exact distances at the centres.
std::vector<std::uint8_t> BuildCodes(const Scene& scene, const core::VoxelGridGeometry& g);

// Geometry and codes together; View() re-creates the non-owning core view
// (cheap), so the struct may be copied and moved freely.
struct OwnedMap {
  core::VoxelGridGeometry geometry{};
  std::vector<std::uint8_t> codes;

  core::VoxelMapView View() const;  // throws std::runtime_error if rejected
};

OwnedMap BuildMap(const Scene& scene, const core::VoxelGridGeometry& g);

inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace ref
