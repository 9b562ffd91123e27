// Utilities (core/clearance/utility_clearance.hpp) against exact geometry:
// one sphere against one capsule over the whole coordinate range, in long
// double by the closed form, and a sweep over random joint configurations
// of a synthetic excavator among pipes, posed by the test itself.
#include "core/clearance/utility_clearance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/clearance/evaluator.hpp"
#include "core/kinematics/excavator_kinematics.hpp"
#include "synthetic_excavator.hpp"
#include "test_tables.hpp"

namespace {

using namespace synthetic_excavator;

// Distance from p to the segment ab, in long double: the clamped projection.
long double SegmentDistance(const long double p[3], const core::Vec3Um& a, const core::Vec3Um& b) {
  const long double d[3] = {static_cast<long double>(b.x) - a.x, static_cast<long double>(b.y) - a.y,
                            static_cast<long double>(b.z) - a.z};
  const long double w[3] = {p[0] - a.x, p[1] - a.y, p[2] - a.z};
  const long double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  long double t = dd > 0 ? (w[0] * d[0] + w[1] * d[1] + w[2] * d[2]) / dd : 0;
  t = std::clamp(t, 0.0L, 1.0L);
  long double sq = 0;
  for (int i = 0; i < 3; ++i) sq += (w[i] - t * d[i]) * (w[i] - t * d[i]);
  return std::sqrt(sq);
}

long double TrueClearance(const core::Vec3Um& p, std::int32_t r, const core::CapsuleUm& c) {
  const long double q[3] = {static_cast<long double>(p.x), static_cast<long double>(p.y),
                            static_cast<long double>(p.z)};
  return SegmentDistance(q, c.a_um, c.b_um) - r - c.radius_um;
}

core::PreparedCapsule Prepared(const core::CapsuleUm& c) {
  core::PreparedCapsule p{};
  EXPECT_TRUE(core::PrepareCapsule(c, p));
  return p;
}

TEST(SphereCapsule, HandCases) {
  const core::PreparedCapsule x = Prepared({{0, 0, 0}, {1000000, 0, 0}, 100000});  // 1 m along x, 10 cm
  const std::int32_t slack = core::kCapsuleClosestSlackUm;
  EXPECT_NEAR(core::SphereCapsuleClearanceUm({500000, 300000, 0}, 50000, x), 150000 - slack, 2);  // beside the middle
  EXPECT_NEAR(core::SphereCapsuleClearanceUm({1300000, 0, 400000}, 0, x), 400000 - slack, 2);     // beyond b: 0.5 m
  EXPECT_NEAR(core::SphereCapsuleClearanceUm({-300000, -400000, 0}, 0, x), 400000 - slack, 2);    // before a
  EXPECT_LT(core::SphereCapsuleClearanceUm({500000, 0, 0}, 10000, x), -100000);                   // inside
  const core::PreparedCapsule point = Prepared({{7, 8, 9}, {7, 8, 9}, 5});                        // a ball
  EXPECT_EQ(point.length_um, 0);
  EXPECT_NEAR(core::SphereCapsuleClearanceUm({7, 8, 3009}, 0, point), 3000 - 5 - slack, 1);
}

TEST(SphereCapsule, OutOfRangeCapsulesAreRefused) {
  core::PreparedCapsule p{};
  const std::int32_t lim = core::kMaxUtilityCoordUm;
  EXPECT_TRUE(core::PrepareCapsule({{-lim, -lim, -lim}, {lim, lim, lim}, core::kMaxUtilityRadiusUm}, p));
  EXPECT_FALSE(core::PrepareCapsule({{0, 0, 0}, {lim + 1, 0, 0}, 1}, p));
  EXPECT_FALSE(core::PrepareCapsule({{0, -lim - 1, 0}, {0, 0, 0}, 1}, p));
  EXPECT_FALSE(core::PrepareCapsule({{0, 0, 0}, {1, 0, 0}, 0}, p));
  EXPECT_FALSE(core::PrepareCapsule({{0, 0, 0}, {1, 0, 0}, -5}, p));
  EXPECT_FALSE(core::PrepareCapsule({{0, 0, 0}, {1, 0, 0}, core::kMaxUtilityRadiusUm + 1}, p));
}

// Every capsule length from µm to the range's diagonal, points near and far
// (the far fallback included): never above the truth, and within the
// documented slack of it wherever the closest point applies.
TEST(SphereCapsule, NeverAboveTheTruthAndTightNearby) {
  std::mt19937_64 rng(41);
  const std::int32_t lim = core::kMaxUtilityCoordUm;
  std::uniform_int_distribution<std::int32_t> coord(-lim, lim);
  std::uniform_int_distribution<std::int32_t> any(INT32_MIN / 2, INT32_MAX / 2);
  std::uniform_int_distribution<int> exponent(0, 29);
  std::uniform_int_distribution<std::int32_t> radius(1, core::kMaxUtilityRadiusUm);
  std::uniform_int_distribution<std::int32_t> sphere(0, 5000000);
  int tight_checked = 0;
  for (int i = 0; i < 60000; ++i) {
    const core::Vec3Um a{coord(rng), coord(rng), coord(rng)};
    const std::int32_t span = std::int32_t{1} << exponent(rng);
    std::uniform_int_distribution<std::int32_t> off(-span, span);
    const core::Vec3Um b{std::clamp(a.x + off(rng), -lim, lim), std::clamp(a.y + off(rng), -lim, lim),
                         std::clamp(a.z + off(rng), -lim, lim)};
    const core::CapsuleUm c{a, b, radius(rng)};
    const core::PreparedCapsule prepared = Prepared(c);
    const bool far = i % 5 == 0;
    std::uniform_int_distribution<std::int32_t> near(-span - 20000000, span + 20000000);
    const core::Vec3Um p = far ? core::Vec3Um{any(rng), any(rng), any(rng)}
                               : core::Vec3Um{static_cast<std::int32_t>(a.x + near(rng) / 2),
                                              static_cast<std::int32_t>(a.y + near(rng) / 2),
                                              static_cast<std::int32_t>(a.z + near(rng) / 2)};
    const std::int32_t r = sphere(rng);
    const long double truth = TrueClearance(p, r, c);
    const std::int32_t got = core::SphereCapsuleClearanceUm(p, r, prepared);
    ASSERT_LE(static_cast<long double>(got), truth) << i;
    const bool closest = std::abs(static_cast<long double>(p.x) - a.x) < 1073741824.0L &&
                         std::abs(static_cast<long double>(p.y) - a.y) < 1073741824.0L &&
                         std::abs(static_cast<long double>(p.z) - a.z) < 1073741824.0L;
    if (closest && truth < INT32_MAX && truth > INT32_MIN) {
      ASSERT_GE(static_cast<long double>(got), truth - 2 * core::kCapsuleClosestSlackUm - 1) << i;
      ++tight_checked;
    }
  }
  EXPECT_GT(tight_checked, 40000);
}

// ---- The sweep: pipes around the synthetic excavator. ----

struct Scene {
  Synthetic s;
  core::ClusterBounds clusters;
  core::SelfScratch bounds;
  core::UtilitySet set;
  std::vector<core::CapsuleUm> capsules;
  core::ExcavatorParams params;
};

// Pipes crossing the machine's reach at random heights and headings, some
// through it (contact), one far away (only its box is tested).
Scene& MakeScene() {
  static Scene scene;
  static bool built = false;
  if (built) return scene;
  built = true;
  std::mt19937_64 rng(43);
  scene.s = MakeSynthetic(rng);
  core::BuildClusterBounds(scene.s.model, scene.clusters);
  core::BuildSelfBounds(scene.s.model, scene.clusters, scene.bounds);
  scene.params = test_support::TestExcavatorParams();
  std::uniform_real_distribution<double> heading(0, 6.283185307179586);
  std::uniform_real_distribution<double> place(-6e6, 6e6);
  std::uniform_real_distribution<double> depth(-3e6, 1e6);
  std::uniform_int_distribution<std::int32_t> radius(50000, 600000);
  for (int i = 0; i < 12; ++i) {
    const double h = heading(rng), x = place(rng), y = place(rng), z = depth(rng);
    const double dx = 8e6 * std::cos(h), dy = 8e6 * std::sin(h);
    scene.capsules.push_back(
        {{static_cast<std::int32_t>(x - dx), static_cast<std::int32_t>(y - dy), static_cast<std::int32_t>(z)},
         {static_cast<std::int32_t>(x + dx), static_cast<std::int32_t>(y + dy), static_cast<std::int32_t>(z + 500000)},
         radius(rng)});
  }
  scene.capsules.push_back({{100000000, 100000000, 0}, {110000000, 100000000, 0}, 300000});  // 100 m away
  for (const core::CapsuleUm& c : scene.capsules) {
    EXPECT_TRUE(core::PrepareCapsule(c, scene.set.capsule[scene.set.count]));
    ++scene.set.count;
  }
  return scene;
}

// The true utility clearance of each link, in double.
std::vector<double> TrueLinkClearances(const Scene& scene, const std::vector<DPose>& poses) {
  std::vector<double> out(core::kExcavatorLinkCount, 1e300);
  for (std::uint32_t l = 0; l < core::kExcavatorLinkCount; ++l) {
    for (const core::SphereUm& sp : scene.s.spheres[l]) {
      double p[3];
      PoseCentre(poses[l], sp.centre_um, p);
      const long double q[3] = {p[0], p[1], p[2]};
      for (const core::CapsuleUm& c : scene.capsules) {
        const double d = static_cast<double>(SegmentDistance(q, c.a_um, c.b_um)) - sp.radius_um - c.radius_um;
        out[l] = std::min(out[l], d);
      }
    }
  }
  return out;
}

core::JointAngles RandomJoints(const core::ExcavatorParams& p, std::mt19937_64& rng) {
  core::JointAngles q{};
  for (std::uint32_t j = 0; j < 4; ++j) {
    std::uniform_int_distribution<std::int64_t> d(p.joint_min[j].raw, p.joint_max[j].raw);
    q.q[j] = {static_cast<std::int32_t>(d(rng))};
  }
  return q;
}

TEST(UtilityClearance, RandomJointsAgainstDoubleGeometry) {
  Scene& scene = MakeScene();
  std::mt19937_64 rng(44);
  const std::int32_t threshold = 1000000;  // 1 m: many links near it, so culling and the exact path both run
  int below = 0, contact = 0, culled_cheaper = 0;
  for (int i = 0; i < 1500; ++i) {
    const core::JointAngles q = RandomJoints(scene.params, rng);
    const core::ExcavatorPoses fk = core::ForwardKinematics(scene.params, q);
    core::WorkCounter work, exact_work;
    const core::UtilityClearance culled = core::EvaluateUtilityClearance(scene.s.model, scene.clusters, scene.bounds,
                                                                         scene.set, fk.link, threshold, false, work);
    const core::UtilityClearance exact = core::EvaluateUtilityClearance(
        scene.s.model, scene.clusters, scene.bounds, scene.set, fk.link, threshold, true, exact_work);
    const std::vector<double> truth = TrueLinkClearances(scene, RefPoses(scene.params, q));
    for (std::uint32_t l = 0; l < core::kExcavatorLinkCount; ++l) {
      ASSERT_LE(culled.link_um[l], truth[l]) << i << " link " << l;  // conservative on both paths
      ASSERT_LE(exact.link_um[l], truth[l]) << i << " link " << l;
      // Tight: the closest point's slack, the pose slack, and the poses' own error.
      ASSERT_GE(exact.link_um[l], truth[l] - 2 * core::kCapsuleClosestSlackUm - core::kUtilityPoseSlackUm - 40)
          << i << " link " << l;
      if (exact.link_um[l] < threshold) {
        ASSERT_EQ(culled.link_um[l], exact.link_um[l]) << i << " link " << l;
      } else {
        ASSERT_GE(culled.link_um[l], threshold) << i << " link " << l;
      }
    }
    if (exact.min_um < threshold) {
      ++below;
      ASSERT_EQ(culled.min_um, exact.min_um) << i;
      ASSERT_EQ(culled.capsule, exact.capsule) << i;
      contact += exact.min_um < 0;
    }
    ASSERT_LT(exact.capsule, scene.set.count - 1) << "the far pipe is never the nearest";
    culled_cheaper += work.Units() < exact_work.Units();
  }
  EXPECT_GT(below, 300) << "the sweep reaches the near cases";
  EXPECT_GT(contact, 50) << "and pipes through the machine";
  EXPECT_GT(culled_cheaper, 1400) << "culling pays";
}

TEST(UtilityClearance, AFarPipeCostsOneBoxTestAPass) {
  Scene& scene = MakeScene();
  core::UtilitySet far{};
  far.capsule[0] = scene.set.capsule[scene.set.count - 1];
  far.count = 1;
  std::mt19937_64 rng(45);
  const core::ExcavatorPoses fk = core::ForwardKinematics(scene.params, RandomJoints(scene.params, rng));
  core::WorkCounter work;
  const core::UtilityClearance u =
      core::EvaluateUtilityClearance(scene.s.model, scene.clusters, scene.bounds, far, fk.link, 100000, false, work);
  EXPECT_EQ(work.capsule_box_tests, 1u);
  EXPECT_EQ(work.capsule_tests, 0u);
  EXPECT_GT(u.min_um, 80000000) << "a lower bound, far above the threshold";
  EXPECT_EQ(u.capsule, 0u);
}

TEST(UtilityClearance, NoCapsulesNoValue) {
  Scene& scene = MakeScene();
  const core::UtilitySet none{};
  const core::ExcavatorPoses fk = core::ForwardKinematics(scene.params, core::JointAngles{});
  core::WorkCounter work;
  const core::UtilityClearance u =
      core::EvaluateUtilityClearance(scene.s.model, scene.clusters, scene.bounds, none, fk.link, 100000, false, work);
  EXPECT_EQ(u.min_um, INT32_MAX);
  EXPECT_EQ(u.capsule, core::kNoUtility);
  EXPECT_EQ(work.Units(), 0u);
}

TEST(UtilityClearance, TheEvaluatorHoldsAtMostItsCapacity) {
  static core::ClearanceEvaluator e;
  for (std::uint32_t i = 0; i < core::kMaxUtilityCapsules; ++i) {
    ASSERT_TRUE(e.AddUtility({{0, 0, 0}, {1000, 0, 0}, 10}));
  }
  EXPECT_FALSE(e.AddUtility({{0, 0, 0}, {1000, 0, 0}, 10}));
  EXPECT_EQ(e.utilities().count, core::kMaxUtilityCapsules);
  e.ClearUtilities();
  EXPECT_FALSE(e.AddUtility({{0, 0, 0}, {1000, 0, 0}, 0})) << "a capsule out of range";
  EXPECT_EQ(e.utilities().count, 0u);
}

}  // namespace
