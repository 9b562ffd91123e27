// The clearance table of method §2 (core/clearance/clearance.hpp) on small
// hand-built maps: the formulas, the outside-the-map rule, poses, minima and
// the voxel-read count.
#include "core/clearance/clearance.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace {

using core::kOutsideMapClearanceUm;
using core::Vec3Um;
using core::WorkCounter;

constexpr std::int32_t kRho = 100000;  // 10 cm
constexpr std::int32_t kStep = 10000;  // 1 cm
constexpr std::uint16_t kN = 4;

struct Fixture {
  std::vector<std::uint8_t> codes;
  core::VoxelMapView map;

  Fixture() : codes(kN * kN * kN) {
    for (std::size_t n = 0; n < codes.size(); ++n) codes[n] = static_cast<std::uint8_t>(10 + n);
    const core::VoxelGridGeometry g{kN, kN, kN, {0, 0, 0}, kRho, kStep};
    const auto r = core::VoxelMapView::Create(g, codes.data(), codes.size());
    EXPECT_TRUE(r.ok());
    map = r.value();
  }
  std::int32_t CodeUm(std::uint32_t i, std::uint32_t j, std::uint32_t k) const {
    return codes[i + kN * (j + kN * k)] * kStep;
  }
};

TEST(Clearance, PointAndSphereFormulas) {
  const Fixture f;
  const std::int32_t hd = f.map.half_diagonal_um();
  EXPECT_EQ(hd, 86603);  // ceil(100000 * sqrt(3) / 2) = ceil(86602.54)
  WorkCounter work;
  EXPECT_EQ(core::PointClearanceUm(f.map, {150000, 250000, 350000}, work), f.CodeUm(1, 2, 3) - hd);
  EXPECT_EQ(core::SphereClearanceUm(f.map, {150000, 250000, 350000}, 30000, work), f.CodeUm(1, 2, 3) - hd - 30000);
  EXPECT_EQ(core::SphereClearanceUm(f.map, {0, 0, 0}, 0, work), f.CodeUm(0, 0, 0) - hd);
  EXPECT_EQ(work.voxel_reads, 3u);
}

TEST(Clearance, OutsideTheMapIsDeeplyInCollision) {
  const Fixture f;
  WorkCounter work;
  const Vec3Um outside[] = {{-1, 0, 0},
                            {0, -1, 0},
                            {0, 0, -1},
                            {kN * kRho, 0, 0},
                            {0, kN * kRho, 0},
                            {0, 0, kN * kRho},
                            {INT32_MIN, INT32_MIN, INT32_MIN},
                            {INT32_MAX, INT32_MAX, INT32_MAX}};
  for (const Vec3Um& p : outside) {
    EXPECT_EQ(core::PointClearanceUm(f.map, p, work), kOutsideMapClearanceUm);
    for (const std::int32_t r : {0, 1, 50000, core::kMaxSphereRadiusUm, INT32_MAX}) {
      EXPECT_EQ(core::SphereClearanceUm(f.map, p, r, work), kOutsideMapClearanceUm);
    }
  }
  EXPECT_EQ(work.voxel_reads, 0u);  // nothing was read
  // Every in-map clearance is far above the outside value, even with the
  // largest radius the tables allow, so "outside" is never mistaken.
  EXPECT_GT(core::SphereClearanceUm(f.map, {0, 0, 0}, core::kMaxSphereRadiusUm, work), kOutsideMapClearanceUm);
}

TEST(Clearance, ExtremeRadiiSaturateInsteadOfOverflowing) {
  // Regression: point - radius overflowed int32 (UB) for radii near the
  // int32 limits.
  const std::uint8_t codes[2] = {0, 255};
  const auto r = core::VoxelMapView::Create({2, 1, 1, {0, 0, 0}, kRho, kStep}, codes, 2);
  ASSERT_TRUE(r.ok());
  WorkCounter work;
  // Code 0: point clearance -hd, minus INT32_MAX is below INT32_MIN.
  EXPECT_EQ(core::SphereClearanceUm(r.value(), {0, 0, 0}, INT32_MAX, work), INT32_MIN);
  // Code 255: a positive point clearance minus INT32_MIN is above INT32_MAX.
  EXPECT_EQ(core::SphereClearanceUm(r.value(), {kRho, 0, 0}, INT32_MIN, work), INT32_MAX);
}

TEST(Clearance, LinkAndManipulatorMinimaWithPoses) {
  const Fixture f;
  const std::int32_t hd = f.map.half_diagonal_um();
  // Link 0: two spheres; link 1: one sphere, rotated a quarter turn about z;
  // link 2: no spheres.
  const core::SphereUm link0[] = {{{50000, 50000, 50000}, 1000}, {{150000, 50000, 50000}, 2000}};
  const core::SphereUm link1[] = {{{100000, 0, 0}, 500}};
  core::ManipulatorModel model{};
  model.links[0] = {link0, 2, core::LinkMode::kSticky};
  model.links[1] = {link1, 1, core::LinkMode::kSlippery};
  model.links[2] = {nullptr, 0, core::LinkMode::kSticky};
  model.link_count = 3;
  core::PoseUm poses[3] = {core::kIdentityPose, core::kIdentityPose, core::kIdentityPose};
  poses[0].translation_um = {100000, 100000, 100000};
  poses[1].rotation = core::RotationZ({core::kQ30One, 0});  // x -> y
  poses[1].translation_um = {250000, 50000, 350000};        // sphere at (250000, 150000, 350000)
  core::ClearanceReport report{};
  WorkCounter work;
  core::EvaluateClearance(f.map, model, poses, report, work);
  const std::int32_t s00 = f.CodeUm(1, 1, 1) - hd - 1000;
  const std::int32_t s01 = f.CodeUm(2, 1, 1) - hd - 2000;
  const std::int32_t s10 = f.CodeUm(2, 1, 3) - hd - 500;
  EXPECT_EQ(report.link_um[0], std::min(s00, s01));
  EXPECT_EQ(report.link_um[1], s10);
  EXPECT_EQ(report.link_um[2], INT32_MAX);
  for (std::uint32_t l = 3; l < core::kMaxLinks; ++l) EXPECT_EQ(report.link_um[l], INT32_MAX);
  EXPECT_EQ(report.manipulator_um, std::min({s00, s01, s10}));
  EXPECT_EQ(work.voxel_reads, 3u);  // one read per sphere

  std::int32_t per_sphere[3] = {0, 0, 0};
  WorkCounter w2;
  core::EvaluateSphereClearances(f.map, model, poses, per_sphere, 3, w2);
  EXPECT_EQ(per_sphere[0], s00);
  EXPECT_EQ(per_sphere[1], s01);
  EXPECT_EQ(per_sphere[2], s10);
  // Capacity is respected: only the first two are written.
  std::int32_t two[3] = {7, 7, 7};
  core::EvaluateSphereClearances(f.map, model, poses, two, 2, w2);
  EXPECT_EQ(two[0], s00);
  EXPECT_EQ(two[1], s01);
  EXPECT_EQ(two[2], 7);
}

TEST(Clearance, ASphereLeavingTheMapMakesTheManipulatorCollide) {
  const Fixture f;
  const core::SphereUm s[] = {{{0, 0, 0}, 1000}};
  core::ManipulatorModel model{};
  model.links[0] = {s, 1, core::LinkMode::kSticky};
  model.link_count = 1;
  core::PoseUm pose = core::kIdentityPose;
  pose.translation_um = {kN * kRho + 5, 0, 0};
  core::ClearanceReport report{};
  WorkCounter work;
  core::EvaluateClearance(f.map, model, &pose, report, work);
  EXPECT_EQ(report.manipulator_um, kOutsideMapClearanceUm);
}

}  // namespace
