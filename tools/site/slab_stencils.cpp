// The corner and trench stencils (method §4): unions of slabs behind their
// surfaces.
#include "tools/site/obstacles.hpp"

#include <algorithm>

#include "tools/site/obstacle_common.hpp"

namespace tools::site {
namespace {

using detail::Fmt;
using detail::FmtVec;
using detail::kInf;
using detail::PosedBoxBounds;
using detail::Quoted;
using detail::SoilMax;

struct LocalBox {
  Vec3 lo, hi;
};

// Corner and trench stencils: unions of slabs behind each surface.
class SlabStencil final : public Obstacle {
 public:
  SlabStencil(ObstacleKind kind, const Pose& pose, std::vector<LocalBox> parts, LocalBox dig, std::string params)
      : kind_(kind), pose_(pose), parts_(std::move(parts)), dig_(dig), params_(std::move(params)) {}
  ObstacleKind Kind() const override { return kind_; }
  std::string Describe() const override {
    return std::string(ObstacleKindName(kind_)) + " stencil" + Quoted(name()) + ": " + params_ + " at " +
           FmtVec(pose_.translation_m);
  }
  Probe Query(const Vec3& p, double cap) const override {
    // Distance to a union is the min over its parts; the deepest part is a
    // lower bound on the union's depth.
    const Vec3 l = pose_.ToLocal(p);
    Probe r{kInf, 0};
    for (const auto& b : parts_) {
      const geo::BoxProbe q = geo::ProbeCentredBox(l - (b.lo + b.hi) * 0.5, (b.hi - b.lo) * 0.5);
      r.distance_m = std::min(r.distance_m, q.distance);
      r.depth_m = std::max(r.depth_m, q.depth);
    }
    r.distance_m = std::min(r.distance_m, cap);
    return r;
  }
  double CubeDistanceBelow(const Vec3& centre, double half_m, double cap) const override {
    const Vec3 l = pose_.ToLocal(centre);
    double best = cap;
    for (const auto& b : parts_) {
      best = std::min(best, geo::CubeToBoxGap(pose_.rotation, l - (b.lo + b.hi) * 0.5, (b.hi - b.lo) * 0.5, half_m));
    }
    return best;
  }
  bool Inside(const Vec3& p) const override {
    const Vec3 l = pose_.ToLocal(p);
    for (const auto& b : parts_) {
      if (l.x >= b.lo.x && l.x <= b.hi.x && l.y >= b.lo.y && l.y <= b.hi.y && l.z >= b.lo.z && l.z <= b.hi.z) {
        return true;
      }
    }
    return false;
  }
  mesh::Aabb Bounds() const override {
    mesh::Aabb b = geo::EmptyAabb();
    for (const auto& part : parts_) geo::Grow(b, PosedBoxBounds(pose_, part.lo, part.hi));
    return b;
  }
  std::vector<mesh::Triangle> Triangulate() const override {
    std::vector<mesh::Triangle> t;
    for (const auto& b : parts_) {
      geo::AppendBoxTriangles(
          b.lo, b.hi, [this](const Vec3& v) { return pose_.ToWorld(v); }, t);
    }
    return t;
  }
  std::vector<Primitive> Primitives() const override {
    std::vector<Primitive> out;
    for (const auto& b : parts_) {
      Primitive prim{Primitive::Shape::kBox, pose_, b.hi - b.lo};
      prim.pose.translation_m = pose_.ToWorld((b.lo + b.hi) * 0.5);
      out.push_back(prim);
    }
    return out;
  }
  bool IsStencil() const override { return true; }
  bool InDigVolume(const Vec3& p, const Soil& soil) const override {
    const Vec3 l = pose_.ToLocal(p);
    return l.x >= dig_.lo.x && l.x <= dig_.hi.x && l.y >= dig_.lo.y && l.y <= dig_.hi.y && l.z >= dig_.lo.z &&
           p.z <= soil.SurfaceZ(p.x, p.y) && !Inside(p);
  }
  mesh::Aabb DigBounds(const Soil& soil) const override {
    mesh::Aabb b = PosedBoxBounds(pose_, dig_.lo, {dig_.hi.x, dig_.hi.y, dig_.lo.z});
    b.max.z = std::max(b.max.z, SoilMax(soil));
    return b;
  }

 private:
  ObstacleKind kind_;
  Pose pose_;
  std::vector<LocalBox> parts_;
  LocalBox dig_;  // z: only the floor level (lo.z) is used; the top is the soil
  std::string params_;
};

}  // namespace

std::unique_ptr<Obstacle> MakeCorner(const Pose& pose, const CornerParams& p) {
  const double w = p.width_m / 2, t = p.thickness_m, floor = -p.depth_m;
  std::vector<LocalBox> parts = {
      {{-p.length_m, -w, floor - t}, {t, w, floor}},  // behind the floor O1
      {{0, -w, floor - t}, {t, w, p.height_m}},       // behind the wall O2
  };
  const LocalBox dig{{-p.length_m, -w, floor}, {0, w, floor}};
  return std::make_unique<SlabStencil>(ObstacleKind::kCorner, pose, std::move(parts), dig,
                                       "floor O1 " + Fmt(p.length_m) + " x " + Fmt(p.width_m) + " m at depth " +
                                           Fmt(p.depth_m) + " m, wall O2 up to " + Fmt(p.height_m) + " m");
}

std::unique_ptr<Obstacle> MakeTrench(const Pose& pose, const TrenchParams& p) {
  const double w = p.width_m / 2, t = p.thickness_m, floor = -p.depth_m;
  std::vector<LocalBox> parts = {
      {{0, -w - t, floor - t}, {p.length_m, w + t, floor}},    // below the floor
      {{0, w, floor - t}, {p.length_m, w + t, p.height_m}},    // behind the left wall
      {{0, -w - t, floor - t}, {p.length_m, -w, p.height_m}},  // behind the right wall
  };
  const LocalBox dig{{0, -w, floor}, {p.length_m, w, floor}};
  return std::make_unique<SlabStencil>(
      ObstacleKind::kTrench, pose, std::move(parts), dig,
      "length " + Fmt(p.length_m) + " m, width " + Fmt(p.width_m) + " m, depth " + Fmt(p.depth_m) + " m");
}

}  // namespace tools::site
