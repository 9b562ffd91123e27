// XYZ point clouds as site obstacles: balls around every point.
#include "tools/site/obstacles.hpp"

#include <algorithm>
#include <cmath>

#include "tools/site/obstacle_common.hpp"

namespace tools::site {
namespace {

using detail::Fmt;
using detail::Quoted;

class PointCloudObstacle final : public Obstacle {
 public:
  PointCloudObstacle(std::vector<Vec3> points, double radius) : tree_(std::move(points)), radius_(radius) {}
  ObstacleKind Kind() const override { return ObstacleKind::kPointCloud; }
  std::string Describe() const override {
    return "point cloud" + Quoted(name()) + ": " + std::to_string(tree_.points().size()) + " points, radius " +
           Fmt(radius_) + " m";
  }
  Probe Query(const Vec3& p, double cap) const override {
    const double nn = std::sqrt(tree_.NearestSq(p, cap + radius_));
    return {std::min(cap, std::max(0.0, nn - radius_)), std::max(0.0, radius_ - nn)};
  }
  // Exact: the cube's distance to the nearest point, less the radius.
  double CubeDistanceBelow(const Vec3& centre, double half, double cap) const override {
    if (Query(centre, cap + half).distance_m <= 0) return -1;
    return std::clamp(std::sqrt(tree_.CubeNearestSq(centre, half, cap + radius_)) - radius_, 0.0, cap);
  }
  bool Inside(const Vec3& p) const override { return tree_.NearestSq(p, radius_ * 2 + 1) <= radius_ * radius_; }
  mesh::Aabb Bounds() const override {
    mesh::Aabb b = tree_.bounds();
    const Vec3 r{radius_, radius_, radius_};
    return {b.min - r, b.max + r};
  }
  std::vector<mesh::Triangle> Triangulate() const override {
    // A small octahedron per point: enough to see the cloud.
    const double r = std::max(radius_, 0.01);
    std::vector<mesh::Triangle> t;
    t.reserve(tree_.points().size() * 8);
    const Vec3 ax[6] = {{r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, r}, {0, 0, -r}};
    for (const auto& p : tree_.points()) {
      for (int sx = 0; sx < 2; ++sx)
        for (int sy = 2; sy < 4; ++sy)
          for (int sz = 4; sz < 6; ++sz) {
            const bool flip = ((sx + sy + sz) % 2) == 1;
            const Vec3 a = p + ax[sx], b = p + ax[sy], c = p + ax[sz];
            t.push_back(flip ? mesh::Triangle{a, c, b} : mesh::Triangle{a, b, c});
          }
    }
    return t;
  }

 private:
  geo::PointKdTree tree_;
  double radius_;
};

}  // namespace

std::unique_ptr<Obstacle> MakePointCloud(std::vector<Vec3> points, double radius) {
  return std::make_unique<PointCloudObstacle>(std::move(points), radius);
}

}  // namespace tools::site
