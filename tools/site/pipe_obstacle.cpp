// Buried pipes as site obstacles: every polyline segment is a capsule (the
// segment swept by a ball), so distances are closed-form and exact.
#include <algorithm>
#include <cmath>

#include "tools/site/obstacle_common.hpp"
#include "tools/site/obstacles.hpp"

namespace tools::site {
namespace {

using detail::Fmt;
using detail::kInf;
using detail::kPi;
using detail::Quoted;

struct Capsule {
  Vec3 a, b;
  double radius;
  mesh::Aabb box;  // of the capsule (segment box grown by the radius)
};

// Distance from p to the segment ab.
double SegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 e = b - a;
  const double len_sq = Dot(e, e);
  const double t = len_sq > 0 ? std::clamp(Dot(p - a, e) / len_sq, 0.0, 1.0) : 0.0;
  const Vec3 d = p - (a + e * t);
  return std::sqrt(Dot(d, d));
}

// Two unit vectors perpendicular to the unit vector u and to each other.
void Perpendiculars(const Vec3& u, Vec3& v, Vec3& w) {
  const Vec3 helper = std::fabs(u.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  v = Cross(u, helper);
  v = v * (1 / std::sqrt(Dot(v, v)));
  w = Cross(u, v);
}

class PipeObstacle final : public Obstacle {
 public:
  explicit PipeObstacle(std::vector<PipeRun> runs) : runs_(std::move(runs)) {
    for (const auto& run : runs_) {
      for (std::size_t i = 0; i + 1 < run.points.size(); ++i) {
        Capsule c{run.points[i], run.points[i + 1], run.radius_m, geo::EmptyAabb()};
        const Vec3 r{c.radius, c.radius, c.radius};
        geo::Grow(c.box, c.a - r);
        geo::Grow(c.box, c.a + r);
        geo::Grow(c.box, c.b - r);
        geo::Grow(c.box, c.b + r);
        geo::Grow(bounds_, c.box);
        capsules_.push_back(c);
      }
    }
  }
  ObstacleKind Kind() const override { return ObstacleKind::kPipe; }
  std::string Describe() const override {
    return "pipe" + Quoted(name()) + ": " + std::to_string(runs_.size()) + " run(s), " +
           std::to_string(capsules_.size()) + " segment(s), radius " + Fmt(runs_.front().radius_m) + " m" +
           (runs_.size() > 1 ? " (first run)" : "");
  }
  Probe Query(const Vec3& p, double cap) const override {
    // The union of capsules: the nearest capsule gives the distance, the
    // deepest a lower bound on the depth.
    Probe r{cap, 0};
    for (const auto& c : capsules_) {
      const double box_sq = geo::AabbDistanceSq(c.box, p);
      if (box_sq > 0 && box_sq >= r.distance_m * r.distance_m) continue;  // neither nearer nor containing p
      const double d = SegmentDistance(p, c.a, c.b) - c.radius;
      r.distance_m = std::min(r.distance_m, std::max(0.0, d));
      r.depth_m = std::max(r.depth_m, -d);
    }
    return r;
  }
  bool Inside(const Vec3& p) const override {
    return std::any_of(capsules_.begin(), capsules_.end(),
                       [&p](const Capsule& c) { return SegmentDistance(p, c.a, c.b) <= c.radius; });
  }
  mesh::Aabb Bounds() const override { return bounds_; }
  std::vector<CapsuleM> Capsules() const override {
    std::vector<CapsuleM> out;
    for (const auto& c : capsules_) out.push_back({c.a, c.b, c.radius});
    return out;
  }
  std::vector<mesh::Triangle> Triangulate() const override {
    // A closed octagonal prism per segment, for pictures.
    constexpr int kSides = 8;
    std::vector<mesh::Triangle> t;
    for (const auto& c : capsules_) {
      const Vec3 axis = c.b - c.a;
      const double len = std::sqrt(Dot(axis, axis));
      if (!(len > 0)) continue;
      Vec3 v, w;
      Perpendiculars(axis * (1 / len), v, w);
      auto rim = [&](const Vec3& centre, int i) {
        const double a = 2 * kPi * i / kSides;
        return centre + (v * std::cos(a) + w * std::sin(a)) * c.radius;
      };
      for (int i = 0; i < kSides; ++i) {
        const Vec3 a0 = rim(c.a, i), a1 = rim(c.a, i + 1), b0 = rim(c.b, i), b1 = rim(c.b, i + 1);
        t.push_back({a0, a1, b1});
        t.push_back({a0, b1, b0});
        t.push_back({c.a, a1, a0});
        t.push_back({c.b, b0, b1});
      }
    }
    return t;
  }

 private:
  std::vector<PipeRun> runs_;
  std::vector<Capsule> capsules_;
  mesh::Aabb bounds_ = geo::EmptyAabb();
};

}  // namespace

std::unique_ptr<Obstacle> MakePipe(std::vector<PipeRun> runs) {
  return std::make_unique<PipeObstacle>(std::move(runs));
}

}  // namespace tools::site
