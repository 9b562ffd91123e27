// The tangent slide (core/filter/tangent_slide.hpp): its arithmetic, the
// surface normal it estimates from the map, and the filter's behaviour on a
// slope that the paper's axis-aligned Λ cannot slide along, judged against
// exact geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "core/filter/tangent_slide.hpp"
#include "host_tests/core/filter/filter_rig.hpp"

namespace {

using core::DirectionQ14;
using core::FilterOutcome;
using core::LinkMode;
using core::SlideRule;
using core::Vec3Um;
using filter_test::PointM;
using filter_test::Rig;

double Dot(const Vec3Um& a, const DirectionQ14& n) {
  return (static_cast<double>(a.x) * n.x + static_cast<double>(a.y) * n.y + static_cast<double>(a.z) * n.z) /
         core::kQ14One;
}

double Length(const Vec3Um& a) {
  return std::sqrt(static_cast<double>(a.x) * a.x + static_cast<double>(a.y) * a.y + static_cast<double>(a.z) * a.z);
}

DirectionQ14 Unit(double x, double y, double z) {
  const double n = std::sqrt(x * x + y * y + z * z);
  return {static_cast<std::int32_t>(std::lround(x / n * core::kQ14One)),
          static_cast<std::int32_t>(std::lround(y / n * core::kQ14One)),
          static_cast<std::int32_t>(std::lround(z / n * core::kQ14One))};
}

TEST(TangentSlide, PassesACommandThatDoesNotPointIntoTheSurface) {
  std::mt19937_64 rng(7);
  for (int n = 0; n < 2000; ++n) {
    const DirectionQ14 normal = Unit(static_cast<double>(rng() % 2001) - 1000, static_cast<double>(rng() % 2001) - 1000,
                                     static_cast<double>(rng() % 2001) - 999);
    Vec3Um d{static_cast<std::int32_t>(rng() % 100001) - 50000, static_cast<std::int32_t>(rng() % 100001) - 50000,
             static_cast<std::int32_t>(rng() % 100001) - 50000};
    if (Dot(d, normal) < 0) d = {-d.x, -d.y, -d.z};
    std::uint64_t kept = 0;
    if (Dot(d, normal) == 0) continue;
    ASSERT_EQ(core::TangentSlide(d, normal, &kept), d);
    ASSERT_EQ(kept, core::NormSquaredUm2(d));
  }
}

TEST(TangentSlide, RemovesTheNormalComponentAndLiftsByAQuarterOfTheSlide) {
  std::mt19937_64 rng(11);
  for (int n = 0; n < 5000; ++n) {
    const DirectionQ14 normal = Unit(static_cast<double>(rng() % 2001) - 1000, static_cast<double>(rng() % 2001) - 1000,
                                     static_cast<double>(rng() % 2001) - 999);
    Vec3Um d{static_cast<std::int32_t>(rng() % 100001) - 50000, static_cast<std::int32_t>(rng() % 100001) - 50000,
             static_cast<std::int32_t>(rng() % 100001) - 50000};
    if (Dot(d, normal) > 0) d = {-d.x, -d.y, -d.z};
    if (Dot(d, normal) >= 0) continue;
    std::uint64_t kept = 0;
    const Vec3Um t = core::TangentSlide(d, normal, &kept);
    // What was kept, in double: d minus its component along n.
    const double along = Dot(d, normal);  // µm, negative: into the surface
    const double kx = d.x - along * normal.x / core::kQ14One, ky = d.y - along * normal.y / core::kQ14One,
                 kz = d.z - along * normal.z / core::kQ14One;
    const double kept_len = std::sqrt(kx * kx + ky * ky + kz * kz);
    ASSERT_NEAR(std::sqrt(static_cast<double>(kept)), kept_len, 3.0);
    // The result leaves the surface by the lift, |kept| / 4, to a few µm
    // (Q14 rounding of n over a 10 cm command).
    ASSERT_NEAR(Dot(t, normal), kept_len / core::kLiftDivisor, 4.0 + 2e-4 * Length(d)) << n;
    ASSERT_GE(Dot(t, normal), 0.0);
    // And never exceeds the command by more than the lift.
    ASSERT_LE(Length(t), Length(d) * (1.0 + 1.0 / core::kLiftDivisor) + 3.0);
  }
}

TEST(TangentSlide, ClimbStepsStraightOutByTheCommandsLength) {
  const DirectionQ14 normal = Unit(1, 0, 2);
  const Vec3Um d{30000, -40000, 0};  // 5 cm
  const Vec3Um c = core::Climb(core::LengthUm(d), normal);
  EXPECT_NEAR(Length(c), 50000.0, 3.0);
  EXPECT_NEAR(Dot(c, normal), 50000.0, 3.0);
}

TEST(TangentSlide, RiseStepsStraightUpByTheCommandsLength) {
  EXPECT_EQ(core::LengthUm({30000, -40000, 0}), 50000);
  EXPECT_EQ(core::LengthUm({0, 0, -7000}), 7000);
  EXPECT_EQ(core::Rise(core::LengthUm({30000, -40000, 0})), (Vec3Um{0, 0, 50000}));
  EXPECT_EQ(core::Rise(0), (Vec3Um{0, 0, 0}));
}

TEST(TangentSlide, OpposedGradientsGiveNoDirection) {
  core::GradientSum sum;
  DirectionQ14 out{};
  EXPECT_FALSE(sum.Direction(out));  // empty
  sum.Add({12, 0, 0});
  sum.Add({-12, 0, 0});
  EXPECT_FALSE(sum.Direction(out));  // they cancel
  sum.Add({0, 0, 7});
  ASSERT_TRUE(sum.Direction(out));
  EXPECT_EQ(out.x, 0);
  EXPECT_EQ(out.z, core::kQ14One);
}

// A plane through (2, 2, 1.5) m rising along +x at `slope_deg`, solid below.
ref::Scene Slope(double slope_deg) {
  const double a = slope_deg * M_PI / 180.0;
  const ref::Vec3 into{std::sin(a), 0, -std::cos(a)};  // points into the solid
  ref::Scene scene;
  scene.Add(ref::HalfSpace{into, into.x * 2.0e6 + into.z * 1.5e6});
  return scene;
}

TEST(CodeGradient, FollowsATiltedPlaneToAFewDegrees) {
  for (double slope : {0.0, 15.0, 30.0, 45.0, 60.0}) {
    Rig rig(ref::BuildMap(Slope(slope), filter_test::StandardGrid()));
    const double a = slope * M_PI / 180.0;
    double worst_deg = 0;
    // Voxels 15 to 45 cm above the plane, along its middle.
    for (std::uint32_t i = 12; i < 28; ++i) {
      for (std::uint32_t k = 5; k < 35; ++k) {
        const core::VoxelIndex v{i, 20, k};
        const core::Vec3Um c = rig.map().CentreOf(v);
        const double height = (-std::sin(a) * (c.x - 2.0e6) + std::cos(a) * (c.z - 1.5e6));
        if (height < 150000 || height > 450000) continue;
        core::WorkCounter work;
        core::GradientSum one;
        one.Add(core::CodeGradient(rig.map(), v, work));
        EXPECT_EQ(work.voxel_reads, core::kMaxReadsPerCodeGradient);
        DirectionQ14 n{};
        ASSERT_TRUE(one.Direction(n));
        const double cosine = (-std::sin(a) * n.x + std::cos(a) * n.z) / core::kQ14One;
        worst_deg = std::max(worst_deg, std::acos(std::min(1.0, cosine)) * 180.0 / M_PI);
      }
    }
    EXPECT_LT(worst_deg, 6.0) << "slope " << slope;
  }
}

TEST(CodeGradient, FlatCodesGiveNoDirection) {
  ref::OwnedMap m = filter_test::HandBuiltMap(filter_test::StandardGrid(), 255);
  Rig rig(m);
  core::WorkCounter work;
  const core::CodeGradientSteps g = core::CodeGradient(rig.map(), {20, 20, 20}, work);
  EXPECT_EQ(g.x, 0);
  EXPECT_EQ(g.y, 0);
  EXPECT_EQ(g.z, 0);
  core::GradientSum sum;
  sum.Add(g);
  DirectionQ14 n{};
  EXPECT_FALSE(sum.Direction(n));
}

struct ClimbRun {
  double progress_m;  // along the slope, up it
  std::map<FilterOutcome, int> outcomes;
  double worst_true_clearance_um;
  int rises;  // climbs straight up
};

// The arm at its reach limit towards -x, the way the slope's normal leans:
// no step can move the link that way.
bool BeforeReachLimit(const core::Vec3Um& t) { return t.x >= 0; }

// A slippery sphere of r = 5 cm, 30 cm from a 30° slope, pushed "in and
// down" (2 cm in x, 2 cm down per step) into it 120 times; the machine
// executes what the filter passes.
ClimbRun PushIntoSlope(SlideRule rule, bool at_reach_limit = false) {
  const double a = 30.0 * M_PI / 180.0;
  const ref::Scene scene = Slope(30.0);
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  rig.SetSlideRule(rule);
  if (at_reach_limit) rig.SetReachable(BeforeReachLimit);
  const Vec3Um start{static_cast<std::int32_t>(1.4e6 - std::sin(a) * 3.0e5), 2000000,
                     static_cast<std::int32_t>(1.5e6 + (1.4e6 - 2.0e6) * std::tan(a) + std::cos(a) * 3.0e5)};
  const std::int32_t radius = 50000, k = 50000;
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, radius}}, LinkMode::kSlippery, start);
  ClimbRun run{0, {}, 1e300, 0};
  for (int step = 0; step < 120; ++step) {
    const core::FilterResult r = rig.Filter({20000, 0, -20000}, k, link);
    ++run.outcomes[r.outcome];
    run.rises += r.outcome == FilterOutcome::kClimbed && r.command_um.x == 0 && r.command_um.y == 0 ? 1 : 0;
    rig.Move(link, r.command_um);
    const Vec3Um p = rig.links()[link].pose.translation_um;
    run.worst_true_clearance_um =
        std::min(run.worst_true_clearance_um, scene.DistanceUm({double(p.x), double(p.y), double(p.z)}) - radius);
  }
  const Vec3Um end = rig.links()[link].pose.translation_um;
  run.progress_m = (std::cos(a) * (end.x - start.x) + std::sin(a) * (end.z - start.z)) * 1e-6;
  return run;
}

TEST(TangentSlide, SlidesUpASlopeThatStopsThePapersRuleAndStaysClearOfK) {
  const ClimbRun paper = PushIntoSlope(SlideRule::kPaperMask);
  const ClimbRun tangent = PushIntoSlope(SlideRule::kMaskThenTangent);
  for (const auto& [o, n] : tangent.outcomes) std::printf("tangent: %s %d\n", core::FilterOutcomeName(o), n);
  for (const auto& [o, n] : paper.outcomes) std::printf("paper: %s %d\n", core::FilterOutcomeName(o), n);
  std::printf("progress up the slope: paper %.3f m, tangent %.3f m\n", paper.progress_m, tangent.progress_m);
  // Λ blocks both components (each points into the slope): the sphere stops.
  EXPECT_LT(paper.progress_m, 0.05);
  EXPECT_GT(paper.outcomes.count(FilterOutcome::kSlipBlocked) ? paper.outcomes.at(FilterOutcome::kSlipBlocked) : 0,
            100);
  // The tangent slide carries it up the slope: the command's along-slope
  // part is 0.52 cm per step, 0.62 m over 120 steps without climbs.
  EXPECT_GT(tangent.progress_m, 0.3);
  EXPECT_GT(tangent.outcomes.count(FilterOutcome::kSlidTangent) ? tangent.outcomes.at(FilterOutcome::kSlidTangent) : 0,
            30);
  // Safety in exact geometry, for both.
  EXPECT_GE(paper.worst_true_clearance_um, 50000.0);
  EXPECT_GE(tangent.worst_true_clearance_um, 50000.0);
}

// The same slope with the arm at a limit that stops every step along the
// normal: where the tangent slide meets a voxel step, the climb fails too, and
// only the step straight up lets the slide go on.
TEST(TangentSlide, RisesStraightUpWhereALimitStopsTheClimbAlongTheNormal) {
  const ClimbRun free = PushIntoSlope(SlideRule::kMaskThenTangent);
  const ClimbRun limited = PushIntoSlope(SlideRule::kMaskThenTangent, true);
  for (const auto& [o, n] : limited.outcomes) std::printf("at the limit: %s %d\n", core::FilterOutcomeName(o), n);
  std::printf("progress up the slope: free %.3f m, at the limit %.3f m, %d rises\n", free.progress_m,
              limited.progress_m, limited.rises);
  EXPECT_EQ(free.rises, 0);  // the climb along the normal always passed there
  EXPECT_GT(limited.rises, 0);
  EXPECT_EQ(limited.outcomes.count(FilterOutcome::kRecheckFailed), 0u);
  EXPECT_EQ(limited.outcomes.count(FilterOutcome::kUnreachable), 0u);
  EXPECT_GT(limited.progress_m, 0.6 * free.progress_m);
  EXPECT_GE(limited.worst_true_clearance_um, 50000.0);
}

// Random scenes and commands: whatever the tangent rule passes is acceptable
// by the filter's rule, within the documented read bound, and never more than
// the command plus its lift.
TEST(TangentSlide, RandomScenesStayWithinTheReadBoundAndTheAcceptanceRule) {
  std::mt19937_64 rng(0x7a5);
  std::map<FilterOutcome, int> outcomes;
  for (int trial = 0; trial < 200; ++trial) {
    Rig rig(ref::BuildMap(filter_test::RandomBalls(rng), filter_test::StandardGrid()));
    rig.SetSlideRule(SlideRule::kMaskThenTangent);
    const std::vector<core::SphereUm> spheres = filter_test::RandomSpheres(rng, 12);
    const Vec3Um origin = filter_test::RandomOrigin(rng);
    const std::uint32_t link = rig.AddLink(spheres, LinkMode::kSlippery, origin);
    const core::ManipulatorModel model = rig.Model();
    const std::int32_t k = static_cast<std::int32_t>(50000 + rng() % 200000);
    for (int call = 0; call < 60; ++call) {
      Vec3Um cmd{static_cast<std::int32_t>(rng() % 60001) - 30000, static_cast<std::int32_t>(rng() % 60001) - 30000,
                 static_cast<std::int32_t>(rng() % 60001) - 30000};
      const core::FilterResult r = rig.Filter(cmd, k, link);
      ++outcomes[r.outcome];
      ASSERT_LE(r.voxel_reads, core::MaxVoxelReadsPerFilter(model.TotalSpheres(), model.links[link].sphere_count,
                                                            SlideRule::kMaskThenTangent));
      if (core::Moves(r.outcome)) {
        const bool clear = r.accepted.manipulator_um >= k;
        const bool not_worse = r.current.manipulator_um < k && r.accepted.manipulator_um >= r.current.manipulator_um;
        ASSERT_TRUE(clear || not_worse) << core::FilterOutcomeName(r.outcome);
        ASSERT_LE(Length(r.command_um), Length(cmd) * (1.0 + 1.0 / core::kLiftDivisor) + 3.0);
        rig.Move(link, r.command_um);
      } else {
        ASSERT_EQ(r.command_um, (Vec3Um{0, 0, 0}));
      }
    }
  }
  for (const auto& [o, n] : outcomes) std::printf(" %s %d", core::FilterOutcomeName(o), n);
  std::printf("\n");
  EXPECT_GT(outcomes[FilterOutcome::kSlidTangent], 50);
  EXPECT_GT(outcomes[FilterOutcome::kSlid], 0);  // Λ first where it keeps as much as the tangent
  EXPECT_GT(outcomes[FilterOutcome::kClimbed], 5);
}

}  // namespace
