// Test fixtures for the soil, metrics and pictures: an axis-aligned box
// obstacle (optionally a stencil with a dig box above it), a machine with
// round numbers, and traces built through the core's own kinematics so the
// teeth and the spheres agree.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/kinematics/excavator_kinematics.hpp"
#include "tools/common/synthetic_excavator.hpp"
#include "tools/sim/run_trace.hpp"
#include "tools/site/site.hpp"

namespace sim_test {

using tools::Vec3;

// Solid: the box [lo, hi]. As a stencil, its dig volume is the box
// [dig_lo, dig_hi] below the soil surface and outside the solid.
class FakeBox : public tools::site::Obstacle {
 public:
  FakeBox(Vec3 lo, Vec3 hi, bool stencil = false, Vec3 dig_lo = {}, Vec3 dig_hi = {})
      : lo_(lo), hi_(hi), stencil_(stencil), dig_lo_(dig_lo), dig_hi_(dig_hi) {}

  tools::site::ObstacleKind Kind() const override {
    return stencil_ ? tools::site::ObstacleKind::kCorner : tools::site::ObstacleKind::kBox;
  }
  std::string Describe() const override { return stencil_ ? "fake stencil box" : "fake box"; }
  tools::site::Probe Query(const Vec3& p, double cap_m) const override {
    const double dx = std::max({lo_.x - p.x, 0.0, p.x - hi_.x});
    const double dy = std::max({lo_.y - p.y, 0.0, p.y - hi_.y});
    const double dz = std::max({lo_.z - p.z, 0.0, p.z - hi_.z});
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    double depth = 0;
    if (Inside(p)) {
      depth = std::min({p.x - lo_.x, hi_.x - p.x, p.y - lo_.y, hi_.y - p.y, p.z - lo_.z, hi_.z - p.z});
    }
    return {std::min(d, cap_m), depth};
  }
  bool Inside(const Vec3& p) const override {
    return p.x >= lo_.x && p.x <= hi_.x && p.y >= lo_.y && p.y <= hi_.y && p.z >= lo_.z && p.z <= hi_.z;
  }
  tools::mesh::Aabb Bounds() const override { return {lo_, hi_}; }
  std::vector<tools::mesh::Triangle> Triangulate() const override {
    const Vec3 v[8] = {{lo_.x, lo_.y, lo_.z}, {hi_.x, lo_.y, lo_.z}, {hi_.x, hi_.y, lo_.z}, {lo_.x, hi_.y, lo_.z},
                       {lo_.x, lo_.y, hi_.z}, {hi_.x, lo_.y, hi_.z}, {hi_.x, hi_.y, hi_.z}, {lo_.x, hi_.y, hi_.z}};
    const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                          {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
    std::vector<tools::mesh::Triangle> t;
    for (const auto& i : f) t.push_back({v[i[0]], v[i[1]], v[i[2]]});
    return t;
  }
  bool IsStencil() const override { return stencil_; }
  bool InDigVolume(const Vec3& p, const tools::site::Soil& soil) const override {
    return stencil_ && p.x >= dig_lo_.x && p.x <= dig_hi_.x && p.y >= dig_lo_.y && p.y <= dig_hi_.y &&
           p.z >= dig_lo_.z && p.z <= soil.SurfaceZ(p.x, p.y) && !Inside(p);
  }
  tools::mesh::Aabb DigBounds(const tools::site::Soil& soil) const override {
    if (!stencil_) return {};
    return {dig_lo_, {dig_hi_.x, dig_hi_.y, std::max(dig_hi_.z, soil.surface_z_m)}};
  }

 private:
  Vec3 lo_, hi_;
  bool stencil_;
  Vec3 dig_lo_, dig_hi_;
};

// A flat site at z = 0 with a floor stencil: solid z in [-2, -1] over
// x in [1, 5], y in [-2, 2]; the dig volume is the same footprint from the
// floor up to the ground (16 m3). Optionally a building box beyond it.
inline tools::site::Site FloorSite(bool with_building = true) {
  tools::site::Site site;
  site.name = "floor test site";
  site.path = "floor_test_site.json";
  site.grid.origin_m = {-2.0123, -6.0123, -3};
  site.grid.extent_m = {14, 12, 8};
  site.soil.surface_z_m = 0;
  site.obstacles.push_back(
      std::make_unique<FakeBox>(Vec3{1, -2, -2}, Vec3{5, 2, -1}, true, Vec3{1, -2, -1}, Vec3{5, 2, 0}));
  if (with_building) site.obstacles.push_back(std::make_unique<FakeBox>(Vec3{10.5, -3, 0}, Vec3{11.5, 3, 3}));
  return site;
}

inline core::BinaryAngle Deg(double d) {
  return core::AngleFromMillidegrees(static_cast<std::int32_t>(std::lround(d * 1000)));
}

// The shared synthetic excavator, mounted as these tests' scenes expect,
// with every joint free to ±179° at 60°/s.
inline core::ExcavatorParams TestParams() {
  core::ExcavatorParams p = tools::SyntheticExcavatorParams();
  p.swing_height_um = 1'000'000;
  p.boom_foot_x_um = 500'000;
  p.boom_foot_z_um = 500'000;
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
    p.joint_min[j] = Deg(-179);
    p.joint_max[j] = Deg(179);
    p.joint_rate_max_per_s[j] = Deg(60);
  }
  return p;
}

inline core::SphereUm Sphere(double x, double y, double z, double r) {
  return {{static_cast<std::int32_t>(std::lround(x * 1e6)), static_cast<std::int32_t>(std::lround(y * 1e6)),
           static_cast<std::int32_t>(std::lround(z * 1e6))},
          static_cast<std::int32_t>(std::lround(r * 1e6))};
}

// The bucket's spheres near the teeth: four across, 0.1 m behind the teeth
// along the bucket's x axis. Their chords of the teeth line span
// ±(0.45 + sqrt(0.2² - 0.1²)).
inline std::vector<core::SphereUm> BucketSpheres() {
  std::vector<core::SphereUm> s;
  for (const double y : {-0.45, -0.15, 0.15, 0.45}) s.push_back(Sphere(1.4, y, 0, 0.2));
  s.push_back(Sphere(0.7, 0, 0, 0.5));
  return s;
}
inline double BucketHalfWidth() { return 0.45 + std::sqrt(0.2 * 0.2 - 0.1 * 0.1); }

inline tools::sim::RunTrace EmptyTrace() {
  tools::sim::RunTrace t;
  t.scenario_name = "test";
  t.period_s = 0.01;
  t.k_m = 0.1;
  t.params = TestParams();
  t.link_spheres = {{Sphere(0, 0, 0.5, 0.5)},
                    {Sphere(0, 0, 0.5, 0.6)},
                    {Sphere(2.8, 0, 0, 0.3)},
                    {Sphere(1.4, 0, 0, 0.25)},
                    BucketSpheres()};
  t.link_names = {"tracks", "house", "boom", "stick", "bucket"};
  t.link_modes = {core::LinkMode::kSticky, core::LinkMode::kSticky, core::LinkMode::kSticky, core::LinkMode::kSticky,
                  core::LinkMode::kSlippery};
  return t;
}

inline core::Vec3Um ToUm(const Vec3& v) {
  return {static_cast<std::int32_t>(std::lround(v.x * 1e6)), static_cast<std::int32_t>(std::lround(v.y * 1e6)),
          static_cast<std::int32_t>(std::lround(v.z * 1e6))};
}

// Appends a sample whose joints put the teeth at `teeth` with the bucket
// pointing straight down; the stored teeth position is the FK's.
inline void AddSample(tools::sim::RunTrace& t, const Vec3& teeth, std::size_t phase = 0) {
  core::JointAngles hint{};
  if (!t.samples.empty()) hint = t.samples.back().actual;
  const core::IkResult ik = core::InverseKinematics(t.params, ToUm(teeth), Deg(-90), hint);
  tools::sim::TraceSample s{};
  s.actual = ik.q;
  const core::ExcavatorPoses poses = core::ForwardKinematics(t.params, ik.q);
  s.teeth_m = {poses.teeth_um.x * 1e-6, poses.teeth_um.y * 1e-6, poses.teeth_um.z * 1e-6};
  s.attitude_rad = -std::numbers::pi / 2;
  s.phase = phase;
  s.telemetry.cycle = static_cast<std::uint32_t>(t.samples.size());
  for (auto& c : s.telemetry.link_clearance_um) c = 5'000'000;
  s.telemetry.outcome = core::FilterOutcome::kFree;
  s.telemetry.voxel_reads = 100;
  t.samples.push_back(s);
}

// A straight teeth path from a to b in n steps (n + 1 samples).
inline void AddLine(tools::sim::RunTrace& t, const Vec3& a, const Vec3& b, std::size_t n, std::size_t phase) {
  for (std::size_t i = 0; i <= n; ++i)
    AddSample(t, a + (b - a) * (static_cast<double>(i) / static_cast<double>(n)), phase);
}

}  // namespace sim_test
