// Sticky mode (method §3.1) and our back-out rule, through FilterCommand.
#include <gtest/gtest.h>

#include <random>

#include "host_tests/core/filter/filter_rig.hpp"

namespace {

using core::FilterOutcome;
using core::LinkMode;
using core::Vec3Um;
using filter_test::M;
using filter_test::PointM;
using filter_test::Rig;

constexpr std::int32_t kRadius = 50000;  // 5 cm
constexpr std::int32_t kK = 100000;      // 10 cm

ref::Scene Wall() {
  ref::Scene s;
  s.Add(ref::HalfSpace{{1, 0, 0}, 3.0e6});  // solid where x >= 3 m
  return s;
}

double ExactClearance(const ref::Scene& scene, const Vec3Um& centre) {
  return scene.DistanceUm(ref::ToRef(centre)) - kRadius;
}

TEST(Sticky, StopsBeforeK) {
  const ref::Scene scene = Wall();
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSticky, PointM(2.05, 2.05, 2.05));
  const Vec3Um step{20000, 7000, 0};  // 2 cm towards the wall, 0.7 cm along it
  int accepted = 0;
  core::FilterResult r{};
  for (int n = 0; n < 200; ++n) {
    r = rig.Filter(step, kK, link);
    if (r.outcome != FilterOutcome::kFree) break;
    ++accepted;
    EXPECT_EQ(r.command_um, step);
    EXPECT_GE(r.accepted.manipulator_um, kK);
    rig.Move(link, r.command_um);
    // The truth is at least what the filter believed.
    EXPECT_GE(ExactClearance(scene, rig.links()[link].pose.translation_um), r.accepted.manipulator_um);
  }
  ASSERT_EQ(r.outcome, FilterOutcome::kStuck) << core::FilterOutcomeName(r.outcome);
  EXPECT_GT(accepted, 10);
  EXPECT_EQ(r.command_um, (Vec3Um{0, 0, 0}));
  EXPECT_FALSE(r.rotation_passed);
  EXPECT_EQ(r.accepted.manipulator_um, r.current.manipulator_um);
  // It stuck while still clear of k, in truth and as estimated...
  const Vec3Um here = rig.links()[link].pose.translation_um;
  EXPECT_GE(r.current.manipulator_um, kK);
  EXPECT_GE(ExactClearance(scene, here), kK);
  // ...because the next step would have gone below k.
  core::WorkCounter work;
  EXPECT_LT(core::SphereClearanceUm(rig.map(), core::Add(here, step), kRadius, work), kK);
  // Sticking does not end control: motion along or away from the wall passes.
  const Vec3Um along{0, 30000, -10000};
  const core::FilterResult r2 = rig.Filter(along, kK, link);
  EXPECT_EQ(r2.outcome, FilterOutcome::kFree);
  EXPECT_EQ(r2.command_um, along);
  const core::FilterResult r3 = rig.Filter({-20000, 0, 0}, kK, link);
  EXPECT_EQ(r3.outcome, FilterOutcome::kFree);
}

TEST(Sticky, PassesAFreeCommandBitForBit) {
  const ref::Scene scene = Wall();
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  const std::uint32_t sticky =
      rig.AddLink({{{0, 0, 0}, kRadius}, {{100000, 0, 0}, 20000}}, LinkMode::kSticky, PointM(1.05, 2.05, 2.05));
  const std::uint32_t slippery = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(1.05, 1.05, 1.05));
  std::mt19937_64 rng(0x51u);
  for (int n = 0; n < 3000; ++n) {
    // Anything up to ±0.9 m per axis, odd values included: far from the
    // wall, every such command is free for either link.
    const Vec3Um cmd{static_cast<std::int32_t>(rng() % 1800001) - 900000,
                     static_cast<std::int32_t>(rng() % 1800001) - 900000,
                     static_cast<std::int32_t>(rng() % 1800001) - 900000};
    const std::uint32_t link = (n % 2) ? sticky : slippery;
    const core::FilterResult r = rig.Filter(cmd, kK, link);
    ASSERT_EQ(r.outcome, FilterOutcome::kFree) << n;
    ASSERT_EQ(r.command_um, cmd);
    ASSERT_TRUE(r.rotation_passed);
    ASSERT_EQ(r.lambda, core::LambdaMask{});
    ASSERT_EQ(r.contact_spheres, 0u);
    ASSERT_GE(r.accepted.manipulator_um, kK);
  }
  // The zero command is free too.
  EXPECT_EQ(rig.Filter({0, 0, 0}, kK, sticky).outcome, FilterOutcome::kFree);
}

struct BackOutCase {
  const char* what;
  Vec3Um command;
  FilterOutcome expected;
};

TEST(Sticky, AMachineBelowKCanBackOut) {
  const ref::Scene scene = Wall();
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  // Centre in voxel x = 28 (centre 2.85 m, 15 cm from the wall): code 15,
  // f = 150000 - 86603 - 50000 = 13397 µm < k.
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSticky, PointM(2.85, 2.05, 2.05));
  const core::FilterResult at_rest = rig.Filter({0, 0, 0}, kK, link);
  ASSERT_EQ(at_rest.current.manipulator_um, 13397);
  EXPECT_EQ(at_rest.outcome, FilterOutcome::kBackOut);  // standing still does not decrease f_r
  const BackOutCase cases[] = {
      {"away, out of the band", {-100000, 0, 0}, FilterOutcome::kFree},
      {"away, same voxel", {-40000, 0, 0}, FilterOutcome::kBackOut},
      {"along the wall", {0, 300000, -200000}, FilterOutcome::kBackOut},
      {"into the wall", {100000, 0, 0}, FilterOutcome::kStuck},
      {"into the wall and along", {100000, 300000, 0}, FilterOutcome::kStuck},
  };
  for (const BackOutCase& c : cases) {
    const core::FilterResult r = rig.Filter(c.command, kK, link);
    EXPECT_EQ(r.outcome, c.expected) << c.what << ": " << core::FilterOutcomeName(r.outcome);
    if (c.expected == FilterOutcome::kStuck) {
      EXPECT_EQ(r.command_um, (Vec3Um{0, 0, 0})) << c.what;
    } else {
      EXPECT_EQ(r.command_um, c.command) << c.what;  // passed unaltered
      EXPECT_GE(r.accepted.manipulator_um, r.current.manipulator_um) << c.what;
    }
  }
  // Deeper in (code 5, f < 0): a step out that is still below k passes.
  rig.Move(link, {100000, 0, 0});
  const core::FilterResult deep = rig.Filter({-100000, 0, 0}, kK, link);
  EXPECT_LT(deep.current.manipulator_um, 0);
  EXPECT_EQ(deep.outcome, FilterOutcome::kBackOut);
  EXPECT_EQ(deep.accepted.manipulator_um, 13397);
}

TEST(Sticky, BackOutIsJudgedOnTheManipulatorMinimum) {
  // Our rule reads "does not decrease f_r", and f_r is the minimum over the
  // links. While link A sits below k, link B may approach an obstacle as
  // long as it stays above A's clearance. Documented here so that a change
  // of the rule is a conscious one.
  const ref::Scene scene = Wall();
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  const std::uint32_t a = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSticky, PointM(2.95, 0.55, 2.05));
  const std::uint32_t b = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSticky, PointM(2.55, 2.05, 2.05));
  (void)a;
  const core::FilterResult r = rig.Filter({200000, 0, 0}, kK, b);  // B from code 45 to code 25, both >= k
  EXPECT_EQ(r.outcome, FilterOutcome::kBackOut);
  const core::FilterResult r2 = rig.Filter({400000, 0, 0}, kK, b);  // B to code 5: now it sets f_r
  EXPECT_EQ(r2.outcome, FilterOutcome::kBackOut);                   // equal to A's: not a decrease
  EXPECT_EQ(r2.accepted.link_um[b], r2.current.link_um[a]);
  const core::FilterResult r3 = rig.Filter({450000, 0, 0}, kK, b);  // B into the wall: code 0
  EXPECT_EQ(r3.outcome, FilterOutcome::kStuck);                     // below A's code 5: decreases f_r
}

}  // namespace
