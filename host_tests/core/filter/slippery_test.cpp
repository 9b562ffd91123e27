// Slippery mode (method §3.2) through FilterCommand with TranslateOneLink:
// walls, floors, corners, the model minimum, the re-check and the borders.
//
// Geometry: ρ = 10 cm, δ = 1 cm, a 4 m cube; spheres of r = 5 cm sit at voxel
// centres ((i + 0.5) * 10 cm), so a sphere whose voxel centre is c cm from
// the obstacle has f = c * 1 cm - 86603 - 50000 µm: 25 cm -> 113397,
// 15 cm -> 13397, 5 cm -> -86603. With k = 5 cm, one voxel step from 25 cm
// to 15 cm is an impending collision.
#include <gtest/gtest.h>

#include <array>
#include <initializer_list>
#include <random>
#include <tuple>

#include "host_tests/core/filter/filter_rig.hpp"

namespace {

using core::FilterOutcome;
using core::LinkMode;
using core::Vec3Um;
using filter_test::CodeRef;
using filter_test::HandBuiltMap;
using filter_test::PointM;
using filter_test::Rig;

constexpr std::int32_t kRadius = 50000;
constexpr std::int32_t kK = 50000;

std::int32_t& Component(Vec3Um& v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }

class WallTest : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(WallTest, RemovesTheNormalComponentAndPassesTheOthersUnchanged) {
  const int axis = std::get<0>(GetParam());
  const int sign = std::get<1>(GetParam());
  ref::Vec3 normal{};
  (axis == 0 ? normal.x : (axis == 1 ? normal.y : normal.z)) = sign;
  ref::Scene scene;
  // sign +: solid beyond 3 m on the axis; sign -: solid below 1 m.
  scene.Add(ref::HalfSpace{normal, sign > 0 ? 3.0e6 : -1.0e6});
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  Vec3Um start = PointM(2.05, 2.05, 2.05);
  Component(start, axis) = sign > 0 ? 2750000 : 1250000;  // 25 cm from the wall
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, start);
  std::mt19937_64 rng(0x61u + static_cast<std::uint64_t>(axis * 2 + (sign > 0)));
  for (int n = 0; n < 500; ++n) {
    Vec3Um cmd{};
    for (int a = 0; a < 3; ++a) {
      Component(cmd, a) = a == axis ? sign * static_cast<std::int32_t>(100000 + rng() % 100001)  // into the wall
                                    : static_cast<std::int32_t>(rng() % 800001) - 400000;        // along it
    }
    const core::FilterResult r = rig.Filter(cmd, kK, link);
    ASSERT_EQ(r.outcome, FilterOutcome::kSlid) << core::FilterOutcomeName(r.outcome);
    Vec3Um expected = cmd;
    Component(expected, axis) = 0;
    ASSERT_EQ(r.command_um, expected);  // the others bit for bit
    ASSERT_FALSE(r.rotation_passed);    // in slippery contact only translations pass (method §4)
    ASSERT_EQ(r.contact_spheres, 1u);
    ASSERT_GE(r.accepted.manipulator_um, kK);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryAxisBothSides, WallTest,
                         ::testing::Combine(::testing::Values(0, 1, 2), ::testing::Values(-1, 1)));

TEST(Slippery, DescendingDiagonallyIntoAFloorKeepsOnlyTheHorizontalComponents) {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{0, 0, -1}, -1.0e6});  // floor: solid where z <= 1 m
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(2.05, 2.05, 1.25));
  std::mt19937_64 rng(0x62u);
  for (int n = 0; n < 500; ++n) {
    const Vec3Um cmd{static_cast<std::int32_t>(rng() % 600001) - 300000,
                     static_cast<std::int32_t>(rng() % 600001) - 300000,
                     -static_cast<std::int32_t>(100000 + rng() % 100001)};
    const core::FilterResult r = rig.Filter(cmd, kK, link);
    if (cmd.x == 0 && cmd.y == 0) {
      ASSERT_EQ(r.outcome, FilterOutcome::kSlipBlocked);
      continue;
    }
    ASSERT_EQ(r.outcome, FilterOutcome::kSlid) << core::FilterOutcomeName(r.outcome);
    ASSERT_EQ(r.command_um, (Vec3Um{cmd.x, cmd.y, 0}));
    ASSERT_EQ(r.lambda, (core::LambdaMask{true, true, false}));
  }
  // Straight down is blocked whole: nothing to slide along.
  const core::FilterResult down = rig.Filter({0, 0, -150000}, kK, link);
  EXPECT_EQ(down.outcome, FilterOutcome::kSlipBlocked);
  EXPECT_EQ(down.command_um, (Vec3Um{0, 0, 0}));
}

TEST(Slippery, IntoTheCornerOfTwoWallsOnlyTheThirdComponentPasses) {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{1, 0, 0}, 3.0e6});
  scene.Add(ref::HalfSpace{{0, 1, 0}, 3.0e6});
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(2.75, 2.75, 2.05));
  const core::FilterResult r = rig.Filter({120000, 110000, -70000}, kK, link);
  EXPECT_EQ(r.outcome, FilterOutcome::kSlid);
  EXPECT_EQ(r.command_um, (Vec3Um{0, 0, -70000}));
  EXPECT_EQ(rig.Filter({120000, 110000, 0}, kK, link).outcome, FilterOutcome::kSlipBlocked);
  // Along one wall, away from the other: passes free or slides.
  const core::FilterResult along = rig.Filter({120000, -110000, 0}, kK, link);
  EXPECT_EQ(along.outcome, FilterOutcome::kSlid);
  EXPECT_EQ(along.command_um, (Vec3Um{0, -110000, 0}));
}

// A hand-built neighbourhood: code 30 everywhere (f = 163397), and code 5
// (f = -86603) where a test puts an obstacle. The sphere sits at the centre
// of voxel (20, 20, 20), (2.05, 2.05, 2.05) m.
class CornerTest : public ::testing::Test {
 protected:
  CornerTest() : map_(HandBuiltMap(filter_test::StandardGrid(), 30)) {}

  core::FilterResult Run(std::initializer_list<std::array<int, 3>> low, const Vec3Um& cmd) {
    ref::OwnedMap m = map_;
    for (const auto& v : low) {
      CodeRef(m, static_cast<std::uint32_t>(20 + v[0]), static_cast<std::uint32_t>(20 + v[1]),
              static_cast<std::uint32_t>(20 + v[2])) = 5;
    }
    Rig rig(m);
    const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(2.05, 2.05, 2.05));
    return rig.Filter(cmd, kK, link);
  }

  ref::OwnedMap map_;
};

TEST_F(CornerTest, EdgeNeighbourLowerFacesNotKeepsTheLargerComponent) {
  // Into the (+x, +y) edge voxel: 8 cm and 6 cm cross into (21, 21, 20).
  core::FilterResult r = Run({{1, 1, 0}}, {80000, 60000, 0});
  EXPECT_EQ(r.outcome, FilterOutcome::kSlid);
  EXPECT_EQ(r.command_um, (Vec3Um{80000, 0, 0}));
  r = Run({{1, 1, 0}}, {60000, 80000, 0});
  EXPECT_EQ(r.outcome, FilterOutcome::kSlid);
  EXPECT_EQ(r.command_um, (Vec3Um{0, 80000, 0}));
  // Ties go to the first of equals (x before y before z).
  r = Run({{1, 1, 0}}, {70000, 70000, 0});
  EXPECT_EQ(r.command_um, (Vec3Um{70000, 0, 0}));
  r = Run({{-1, 1, 0}}, {-70000, 70000, 0});  // the sign does not matter, the magnitude does
  EXPECT_EQ(r.command_um, (Vec3Um{-70000, 0, 0}));
  r = Run({{0, 1, -1}}, {0, 70000, -70000});
  EXPECT_EQ(r.command_um, (Vec3Um{0, 70000, 0}));
  r = Run({{1, 0, 1}}, {70000, 0, 70000});
  EXPECT_EQ(r.command_um, (Vec3Um{70000, 0, 0}));
  r = Run({{1, 0, 1}}, {69999, 0, 70000});
  EXPECT_EQ(r.command_um, (Vec3Um{0, 0, 70000}));
  // An uncommanded third component stays zero: nothing is added.
  r = Run({{1, 1, 0}}, {80000, 60000, 0});
  EXPECT_EQ(r.command_um.z, 0);
}

TEST_F(CornerTest, ThreeComponentCornerKeepsOnlyTheLargest) {
  struct Case {
    Vec3Um cmd;
    Vec3Um expected;
  };
  const Case cases[] = {
      {{60000, 70000, 80000}, {0, 0, 80000}}, {{80000, 70000, 60000}, {80000, 0, 0}},
      {{60000, 80000, 70000}, {0, 80000, 0}}, {{70000, 70000, 70000}, {70000, 0, 0}},  // all equal: x
      {{60000, 70000, 70000}, {0, 70000, 0}},                                          // y and z tie above x: y
      {{70000, 60000, 70000}, {70000, 0, 0}},                                          // x and z tie: x
  };
  for (const Case& c : cases) {
    const core::FilterResult r = Run({{1, 1, 1}}, c.cmd);
    EXPECT_EQ(r.outcome, FilterOutcome::kSlid) << c.cmd.x << "," << c.cmd.y << "," << c.cmd.z;
    EXPECT_EQ(r.command_um, c.expected) << c.cmd.x << "," << c.cmd.y << "," << c.cmd.z;
  }
  // Mirrored: (-, +, -) into the (-1, +1, -1) corner.
  const core::FilterResult r = Run({{-1, 1, -1}}, {-60000, 70000, -80000});
  EXPECT_EQ(r.command_um, (Vec3Um{0, 0, -80000}));
}

TEST(Slippery, OneBlockingSphereBlocksThatComponentForTheWholeModel) {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{1, 0, 0}, 3.0e6});    // wall x >= 3 m
  scene.Add(ref::HalfSpace{{0, 0, -1}, -0.5e6});  // floor z <= 0.5 m
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  // A at (2.75, 2.05, 2.05), 25 cm from the wall; B at (1.75, 2.05, 0.75),
  // 25 cm above the floor. One rigid link.
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}, {{-1000000, 0, -1300000}, kRadius}},
                                         LinkMode::kSlippery, PointM(2.75, 2.05, 2.05));
  const core::FilterResult r = rig.Filter({100000, 100000, -100000}, kK, link);
  EXPECT_EQ(r.outcome, FilterOutcome::kSlid);
  EXPECT_EQ(r.contact_spheres, 2u);
  // A's wall removes x, B's floor removes z, for both spheres.
  EXPECT_EQ(r.lambda, (core::LambdaMask{false, true, false}));
  EXPECT_EQ(r.command_um, (Vec3Um{0, 100000, 0}));
  // Only A in contact: x is removed, z passes for the whole link.
  const core::FilterResult only_a = rig.Filter({100000, 100000, 0}, kK, link);
  EXPECT_EQ(only_a.contact_spheres, 1u);
  EXPECT_EQ(only_a.command_um, (Vec3Um{0, 100000, 0}));
}

TEST(Slippery, OnlySpheresThatWouldCollideTakePartInLambda) {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{1, 0, 0}, 3.0e6});
  scene.Add(ref::HalfSpace{{0, 0, -1}, -0.5e6});
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  // A near the wall; B 55 cm above the floor: its -z neighbour is lower, but
  // one step down leaves it at 45 cm, far above k, so it must not block z.
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}, {{-1000000, 0, -1000000}, kRadius}},
                                         LinkMode::kSlippery, PointM(2.75, 2.05, 2.05));
  const core::FilterResult r = rig.Filter({100000, 0, -100000}, kK, link);
  EXPECT_EQ(r.outcome, FilterOutcome::kSlid);
  EXPECT_EQ(r.contact_spheres, 1u);
  EXPECT_EQ(r.command_um, (Vec3Um{0, 0, -100000}));
}

TEST(Slippery, RecheckFailsWhenTheLocalPredictionIsWrong) {
  // Sliding along the floor towards a wall 95 cm away: the voxel test at
  // X_m sees only the floor (its +x neighbour is as far from the obstacles
  // as its own voxel), removes z and keeps x, but x alone runs into the wall.
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{1, 0, 0}, 3.0e6});
  scene.Add(ref::HalfSpace{{0, 0, -1}, -0.5e6});
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(2.05, 2.05, 0.75));
  const core::FilterResult r = rig.Filter({900000, 0, -100000}, kK, link);
  EXPECT_EQ(r.outcome, FilterOutcome::kRecheckFailed) << core::FilterOutcomeName(r.outcome);
  EXPECT_EQ(r.lambda, (core::LambdaMask{true, true, false}));
  EXPECT_EQ(r.command_um, (Vec3Um{0, 0, 0}));  // falls back to zero motion
  EXPECT_EQ(r.accepted.manipulator_um, r.current.manipulator_um);
  // The same slide, short of the wall, passes.
  const core::FilterResult ok = rig.Filter({300000, 0, -100000}, kK, link);
  EXPECT_EQ(ok.outcome, FilterOutcome::kSlid);
  EXPECT_EQ(ok.command_um, (Vec3Um{300000, 0, 0}));
}

TEST(Slippery, RecheckCoversStickyLinksThatMoveWithTheCommand) {
  // A bucket (slippery) on a stick (sticky) that moves rigidly with it: the
  // bucket touches the floor, Λ keeps x, and x carries the stick into the
  // wall. The re-check over the whole manipulator catches it.
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{1, 0, 0}, 3.0e6});
  scene.Add(ref::HalfSpace{{0, 0, -1}, -0.5e6});
  const ref::OwnedMap owned = ref::BuildMap(scene, filter_test::StandardGrid());
  const core::VoxelMapView map = owned.View();
  const core::SphereUm bucket[] = {{{0, 0, 0}, kRadius}};
  const core::SphereUm stick[] = {{{0, 0, 0}, kRadius}};
  core::ManipulatorModel model{};
  model.links[0] = {bucket, 1, LinkMode::kSlippery};
  model.links[1] = {stick, 1, LinkMode::kSticky};
  model.link_count = 2;
  const core::PoseUm current[2] = {{core::kIdentityQ30, PointM(2.05, 2.05, 0.75)},
                                   {core::kIdentityQ30, PointM(2.75, 2.05, 2.05)}};
  auto both_move = [&](const Vec3Um& t, core::Attitude, core::PoseUm* out) {
    for (int l = 0; l < 2; ++l) out[l] = {current[l].rotation, core::Add(current[l].translation_um, t)};
    return true;
  };
  core::PoseProvider provider(both_move);
  core::FilterWorkspace ws{};
  core::ClearanceEvaluator clearance(map, model, core::ClearancePath::kExact);
  const core::FilterResult r = core::FilterCommand(clearance, current, {100000, 0, -100000}, {kK, 0}, provider, ws);
  EXPECT_EQ(r.outcome, FilterOutcome::kRecheckFailed) << core::FilterOutcomeName(r.outcome);
  EXPECT_EQ(r.lambda, (core::LambdaMask{true, true, false}));
  EXPECT_EQ(r.command_um, (Vec3Um{0, 0, 0}));
  // If only the sticky link would collide, there is nothing to slide along:
  // the commanded (slippery) link has no contact sphere, so it is sticky.
  const core::FilterResult stuck = core::FilterCommand(clearance, current, {100000, 0, 0}, {kK, 0}, provider, ws);
  EXPECT_EQ(stuck.contact_spheres, 0u);
  EXPECT_EQ(stuck.outcome, FilterOutcome::kStuck);
}

TEST(Slippery, AStickyLinkCollidingIsStuck) {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{1, 0, 0}, 3.0e6});
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSticky, PointM(2.75, 2.05, 2.05));
  const core::FilterResult r = rig.Filter({100000, 50000, 0}, kK, link);
  EXPECT_EQ(r.outcome, FilterOutcome::kStuck);
  EXPECT_EQ(r.command_um, (Vec3Um{0, 0, 0}));
  EXPECT_EQ(r.lambda, core::LambdaMask{});  // no slippery step was taken
}

TEST(Slippery, LeavingTheMapIsACollision) {
  Rig rig(HandBuiltMap(filter_test::StandardGrid(), 255));  // no obstacle at all
  // In the last voxel on x (3.9 m to 4 m).
  const std::uint32_t slippery = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(3.95, 2.05, 2.05));
  const std::uint32_t sticky = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSticky, PointM(2.05, 3.95, 2.05));
  core::FilterResult r = rig.Filter({100000, 50000, 0}, kK, slippery);
  EXPECT_EQ(r.outcome, FilterOutcome::kSlid);
  EXPECT_EQ(r.command_um, (Vec3Um{0, 50000, 0}));  // the neighbour outside reads 0: "towards an obstacle"
  r = rig.Filter({100000, 0, 0}, kK, slippery);
  EXPECT_EQ(r.outcome, FilterOutcome::kSlipBlocked);
  r = rig.Filter({0, 100000, 0}, kK, sticky);
  EXPECT_EQ(r.outcome, FilterOutcome::kStuck);
  EXPECT_EQ(r.accepted.manipulator_um, r.current.manipulator_um);
  // 5 cm short of the border, it passes: the sphere's centre is still in.
  r = rig.Filter({0, 40000, 0}, kK, sticky);
  EXPECT_EQ(r.outcome, FilterOutcome::kFree);
}

TEST(Slippery, AMachineAlreadyOutsideTheMapIsOnlyHeldByTheCycle) {
  // Documented behaviour, not a goal: with every sphere outside the map,
  // f_r is the constant kOutsideMapClearanceUm, so by the back-out rule a
  // command that keeps it outside "does not decrease f_r" and passes. The
  // map must cover the whole reachable envelope; the cycle's kClearanceLost
  // fault is what stops a machine that is found outside it.
  Rig rig(HandBuiltMap(filter_test::StandardGrid(), 255));
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSticky, PointM(4.5, 2.05, 2.05));
  const core::FilterResult r = rig.Filter({100000, 0, 0}, kK, link);
  EXPECT_EQ(r.current.manipulator_um, core::kOutsideMapClearanceUm);
  EXPECT_EQ(r.outcome, FilterOutcome::kBackOut);
  // Coming back into the map increases f_r: passes free.
  EXPECT_EQ(rig.Filter({-600000, 0, 0}, kK, link).outcome, FilterOutcome::kFree);
}

}  // namespace
