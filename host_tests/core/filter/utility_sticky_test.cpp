// Buried utilities through FilterCommand: sticky for every link, the
// slippery one included. A pipe is not in the map; the filter checks its
// capsule exactly, and the test checks the truth in long double.
#include <gtest/gtest.h>

#include <cmath>

#include "host_tests/core/filter/filter_rig.hpp"

namespace {

using core::FilterOutcome;
using core::LinkMode;
using core::Vec3Um;
using filter_test::PointM;
using filter_test::Rig;

constexpr std::int32_t kRadius = 50000;  // 5 cm
constexpr std::int32_t kK = 50000;       // 5 cm

// A pipe of 10 cm radius along y, lying on the floor z = 1 m at x = 3 m.
constexpr core::CapsuleUm kPipe{{3000000, 0, 1100000}, {3000000, 4000000, 1100000}, 100000};

double TruePipeClearance(const Vec3Um& p) {
  const double dx = p.x - 3.0e6, dz = p.z - 1.1e6;
  return std::sqrt(dx * dx + dz * dz) - kPipe.radius_um - kRadius;  // beside the segment's middle
}

ref::Scene Floor() {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{0, 0, -1}, -1.0e6});  // solid where z <= 1 m
  return scene;
}

TEST(UtilitySticky, ASlideAlongTheFloorStopsAtThePipe) {
  Rig rig(ref::BuildMap(Floor(), filter_test::StandardGrid()));
  rig.AddUtility(kPipe);
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(2.05, 2.05, 1.25));
  const Vec3Um cmd{20000, 0, -20000};  // towards the pipe and down into the floor
  int slid = 0;
  core::FilterResult r{};
  for (int n = 0; n < 200; ++n) {
    r = rig.Filter(cmd, kK, link);
    if (!core::Moves(r.outcome)) break;
    if (core::IsSlide(r.outcome)) {
      ++slid;
      ASSERT_EQ(r.command_um, (Vec3Um{20000, 0, 0})) << "the floor's component removed";
    }
    rig.Move(link, r.command_um);
    ASSERT_GE(TruePipeClearance(rig.links()[link].pose.translation_um), kK) << n;
  }
  EXPECT_GT(slid, 10) << "it slid along the floor first";
  EXPECT_EQ(r.outcome, FilterOutcome::kStuck) << core::FilterOutcomeName(r.outcome);
  EXPECT_EQ(r.command_um, (Vec3Um{0, 0, 0}));
  const Vec3Um here = rig.links()[link].pose.translation_um;
  EXPECT_GE(TruePipeClearance(here), kK);
  EXPECT_LT(TruePipeClearance(here), kK + 20000 + 1000) << "stopped within one step of k";
  EXPECT_GE(r.current.utility_um, kK);
  EXPECT_EQ(r.current.utility_capsule, 0u);
  EXPECT_LE(r.current.manipulator_um, r.current.utility_um) << "the pipe counts in f_r";
  // Along the pipe: its clearance does not fall, so the motion passes.
  const core::FilterResult along = rig.Filter({0, 30000, -10000}, kK, link);
  EXPECT_TRUE(core::Moves(along.outcome)) << core::FilterOutcomeName(along.outcome);
  EXPECT_EQ(along.command_um.x, 0);
  EXPECT_EQ(along.command_um.y, 30000);
  // And away from it.
  EXPECT_EQ(rig.Filter({-30000, 0, 0}, kK, link).outcome, FilterOutcome::kFree);
}

TEST(UtilitySticky, WithoutThePipeTheSameSlideGoesOn) {
  Rig rig(ref::BuildMap(Floor(), filter_test::StandardGrid()));
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(2.05, 2.05, 1.25));
  for (int n = 0; n < 60; ++n) {
    const core::FilterResult r = rig.Filter({20000, 0, -20000}, kK, link);
    ASSERT_TRUE(core::Moves(r.outcome)) << n << " " << core::FilterOutcomeName(r.outcome);
    ASSERT_EQ(r.current.utility_um, INT32_MAX);
    rig.Move(link, r.command_um);
  }
  EXPECT_GT(rig.links()[link].pose.translation_um.x, 3000000) << "over where the pipe would lie";
}

TEST(UtilitySticky, ASlipperyLinkInFreeSpaceStopsAtAPipe) {
  Rig rig(ref::BuildMap(ref::Scene{}, filter_test::StandardGrid()));
  rig.AddUtility(kPipe);
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(2.05, 2.05, 1.1));
  core::FilterResult r{};
  int moved = 0;
  for (int n = 0; n < 200; ++n) {
    r = rig.Filter({25000, 5000, 0}, kK, link);
    if (r.outcome != FilterOutcome::kFree) break;
    ++moved;
    rig.Move(link, r.command_um);
  }
  EXPECT_GT(moved, 10);
  EXPECT_EQ(r.outcome, FilterOutcome::kStuck) << "no slide along a pipe: " << core::FilterOutcomeName(r.outcome);
  EXPECT_EQ(r.contact_spheres, 0u) << "the map sees no contact: the pipe is not in it";
  EXPECT_GE(TruePipeClearance(rig.links()[link].pose.translation_um), kK);
}

TEST(UtilitySticky, BelowKOnlyBackingAwayPasses) {
  Rig rig(ref::BuildMap(ref::Scene{}, filter_test::StandardGrid()));
  rig.AddUtility(kPipe);
  // 3 cm from the pipe's surface: below k already (a machine that drifted).
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(2.82, 2.0, 1.1));
  const core::FilterResult towards = rig.Filter({10000, 0, 0}, kK, link);
  EXPECT_EQ(towards.outcome, FilterOutcome::kStuck);
  const core::FilterResult away = rig.Filter({-10000, 0, 0}, kK, link);
  EXPECT_EQ(away.outcome, FilterOutcome::kBackOut) << core::FilterOutcomeName(away.outcome);
  EXPECT_GT(away.accepted.utility_um, away.current.utility_um);
}

}  // namespace
