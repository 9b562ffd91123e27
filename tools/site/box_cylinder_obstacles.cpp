// Posed boxes and cylinders: exact distances from their local frames.
#include "tools/site/obstacles.hpp"

#include <algorithm>
#include <cmath>

#include "tools/site/obstacle_common.hpp"

namespace tools::site {
namespace {

using detail::Fmt;
using detail::FmtVec;
using detail::kPi;
using detail::PosedBoxBounds;
using detail::Quoted;

class BoxObstacle final : public Obstacle {
 public:
  BoxObstacle(const Pose& pose, const Vec3& size) : pose_(pose), half_(size * 0.5) {}
  ObstacleKind Kind() const override { return ObstacleKind::kBox; }
  std::string Describe() const override {
    return "box" + Quoted(name()) + ": " + Fmt(2 * half_.x) + " x " + Fmt(2 * half_.y) + " x " + Fmt(2 * half_.z) +
           " m at " + FmtVec(pose_.translation_m);
  }
  Probe Query(const Vec3& p, double cap) const override {
    const geo::BoxProbe b = geo::ProbeCentredBox(pose_.ToLocal(p), half_);
    return {std::min(b.distance, cap), b.depth};
  }
  double CubeDistanceBelow(const Vec3& centre, double half_m, double cap) const override {
    return std::min(cap, geo::CubeToBoxGap(pose_.rotation, pose_.ToLocal(centre), half_, half_m));
  }
  bool Inside(const Vec3& p) const override {
    const Vec3 l = pose_.ToLocal(p);
    return std::fabs(l.x) <= half_.x && std::fabs(l.y) <= half_.y && std::fabs(l.z) <= half_.z;
  }
  mesh::Aabb Bounds() const override { return PosedBoxBounds(pose_, half_ * -1.0, half_); }
  std::vector<mesh::Triangle> Triangulate() const override {
    std::vector<mesh::Triangle> t;
    geo::AppendBoxTriangles(
        half_ * -1.0, half_, [this](const Vec3& v) { return pose_.ToWorld(v); }, t);
    return t;
  }
  std::vector<Primitive> Primitives() const override { return {Primitive{Primitive::Shape::kBox, pose_, half_ * 2.0}}; }

 private:
  Pose pose_;
  Vec3 half_;
};

class CylinderObstacle final : public Obstacle {
 public:
  CylinderObstacle(const Pose& pose, double radius, double length)
      : pose_(pose), radius_(radius), half_length_(length / 2) {}
  ObstacleKind Kind() const override { return ObstacleKind::kCylinder; }
  std::string Describe() const override {
    return "cylinder" + Quoted(name()) + ": radius " + Fmt(radius_) + " m, length " + Fmt(2 * half_length_) + " m at " +
           FmtVec(pose_.translation_m);
  }
  Probe Query(const Vec3& p, double cap) const override {
    // The solid is a disc times an interval: the distance is the norm of
    // the radial and axial excesses, exactly.
    const Vec3 l = pose_.ToLocal(p);
    const double radial = std::hypot(l.x, l.y) - radius_;
    const double axial = std::fabs(l.z) - half_length_;
    const double orr = std::max(radial, 0.0), oa = std::max(axial, 0.0);
    return {std::min(cap, std::sqrt(orr * orr + oa * oa)), std::max(0.0, -std::max(radial, axial))};
  }
  // The cylinder is convex: the gap across its supporting plane at the
  // point nearest the cube's centre.
  double CubeDistanceBelow(const Vec3& centre, double half_m, double cap) const override {
    const Vec3 l = pose_.ToLocal(centre);
    const double rho = std::hypot(l.x, l.y);
    const double scale = rho > radius_ ? radius_ / rho : 1.0;
    const Vec3 nearest{l.x * scale, l.y * scale, std::clamp(l.z, -half_length_, half_length_)};
    const Vec3 offset = l - nearest;
    if (Dot(offset, offset) <= 0) return -1;
    return std::clamp(geo::GapAcrossSupportPlane(pose_.rotation, offset, half_m), 0.0, cap);
  }
  bool Inside(const Vec3& p) const override {
    const Vec3 l = pose_.ToLocal(p);
    return std::hypot(l.x, l.y) <= radius_ && std::fabs(l.z) <= half_length_;
  }
  mesh::Aabb Bounds() const override {
    return PosedBoxBounds(pose_, {-radius_, -radius_, -half_length_}, {radius_, radius_, half_length_});
  }
  std::vector<mesh::Triangle> Triangulate() const override {
    // A circumscribed prism, so the picture never shows less than the solid.
    constexpr int kSides = 32;
    const double r = radius_ / std::cos(kPi / kSides);
    std::vector<mesh::Triangle> t;
    const Vec3 top = pose_.ToWorld({0, 0, half_length_}), bottom = pose_.ToWorld({0, 0, -half_length_});
    for (int i = 0; i < kSides; ++i) {
      const double a0 = 2 * kPi * i / kSides, a1 = 2 * kPi * (i + 1) / kSides;
      const Vec3 p0{r * std::cos(a0), r * std::sin(a0), 0}, p1{r * std::cos(a1), r * std::sin(a1), 0};
      const Vec3 b0 = pose_.ToWorld(p0 + Vec3{0, 0, -half_length_}), b1 = pose_.ToWorld(p1 + Vec3{0, 0, -half_length_});
      const Vec3 t0 = pose_.ToWorld(p0 + Vec3{0, 0, half_length_}), t1 = pose_.ToWorld(p1 + Vec3{0, 0, half_length_});
      t.push_back({b0, b1, t1});
      t.push_back({b0, t1, t0});
      t.push_back({top, t0, t1});
      t.push_back({bottom, b1, b0});
    }
    return t;
  }
  std::vector<Primitive> Primitives() const override {
    return {Primitive{Primitive::Shape::kCylinder, pose_, {radius_, radius_, 2 * half_length_}}};
  }

 private:
  Pose pose_;
  double radius_;
  double half_length_;
};

}  // namespace

std::unique_ptr<Obstacle> MakeBox(const Pose& pose, const Vec3& size) {
  return std::make_unique<BoxObstacle>(pose, size);
}

std::unique_ptr<Obstacle> MakeCylinder(const Pose& pose, double radius, double length) {
  return std::make_unique<CylinderObstacle>(pose, radius, length);
}

}  // namespace tools::site
