// Self-collision (core/clearance/self_clearance.hpp) against exact geometry:
// hand cases of one sphere pair, its overflow edges, the pair numbering, and
// a sweep over random joint configurations of a synthetic excavator whose
// posed spheres the test computes itself, in double precision, from the
// joint angles (its own chain, not core::ForwardKinematics).
#include "core/clearance/self_clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/kinematics/excavator_kinematics.hpp"
#include "synthetic_excavator.hpp"
#include "test_tables.hpp"

namespace {

constexpr std::int32_t kMax = INT32_MAX;
constexpr std::int32_t kMin = INT32_MIN;

long double TrueDistance(const core::Vec3Um& a, const core::Vec3Um& b) {
  const long double dx = static_cast<long double>(a.x) - b.x, dy = static_cast<long double>(a.y) - b.y,
                    dz = static_cast<long double>(a.z) - b.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

TEST(SphereSphereClearance, HandCases) {
  EXPECT_EQ(core::SphereSphereClearanceUm({0, 0, 0}, 1, {3, 4, 0}, 1), 3);        // |d| = 5 exactly
  EXPECT_EQ(core::SphereSphereClearanceUm({0, 0, 0}, 0, {1, 1, 0}, 0), 1);        // floor(√2)
  EXPECT_EQ(core::SphereSphereClearanceUm({0, 0, 0}, 0, {1, 1, 1}, 0), 1);        // floor(√3)
  EXPECT_EQ(core::SphereSphereClearanceUm({5, 5, 5}, 10, {5, 5, 5}, 20), -30);    // concentric
  EXPECT_EQ(core::SphereSphereClearanceUm({0, 0, 0}, -7, {100, 0, 0}, -3), 100);  // a negative radius is a point
  EXPECT_EQ(core::SphereSphereClearanceUm({0, 0, 0}, 0, {1000000, 0, 0}, 0), 1000000);
  // 2^31 - 1 on every axis: the widest exact case, squares near 3 * 2^62.
  const std::int32_t big = kMax;
  const std::int32_t v = core::SphereSphereClearanceUm({0, 0, 0}, 0, {big, big, big}, 0);
  EXPECT_EQ(v, kMax) << "floor(√3 (2^31 - 1)) saturates";
  const std::int32_t h = core::SphereSphereClearanceUm({0, 0, 0}, kMax, {big, big, big}, 0);
  EXPECT_LE(static_cast<long double>(h), TrueDistance({0, 0, 0}, {big, big, big}) - kMax);
  EXPECT_GE(static_cast<long double>(h), TrueDistance({0, 0, 0}, {big, big, big}) - kMax - 1);
}

TEST(SphereSphereClearance, OverflowEdgesStayBelowTheTruth) {
  // Opposite corners of int32: differences of 2^32 - 1, beyond the exact range.
  EXPECT_EQ(core::SphereSphereClearanceUm({kMin, kMin, kMin}, 0, {kMax, kMax, kMax}, 0), kMax);
  EXPECT_EQ(core::SphereSphereClearanceUm({kMin, 0, 0}, kMax, {kMax, 0, 0}, kMax), 1);  // 2^32 - 1 - 2 (2^31 - 1)
  EXPECT_EQ(core::SphereSphereClearanceUm({0, 0, 0}, kMax, {0, 0, 0}, kMax), kMin);     // saturated, not wrapped
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::int32_t> any(kMin, kMax);
  std::uniform_int_distribution<std::int32_t> radius(-1000, kMax);
  for (int i = 0; i < 20000; ++i) {
    const core::Vec3Um a{any(rng), any(rng), any(rng)}, b{any(rng), any(rng), any(rng)};
    const std::int32_t ra = radius(rng), rb = radius(rng);
    const long double truth = TrueDistance(a, b) - std::max(ra, 0) - std::max(rb, 0);
    const std::int32_t got = core::SphereSphereClearanceUm(a, ra, b, rb);
    // Below int32 the value saturates at INT32_MIN (deeply in contact either way).
    ASSERT_LE(static_cast<long double>(got), std::max(truth, static_cast<long double>(kMin)) + 1e-6L) << i;
    // Tight where it fits int32 and the exact square root applies.
    if (truth < kMax && truth > kMin && std::abs(static_cast<long double>(a.x) - b.x) < 2147483648.0L &&
        std::abs(static_cast<long double>(a.y) - b.y) < 2147483648.0L &&
        std::abs(static_cast<long double>(a.z) - b.z) < 2147483648.0L) {
      ASSERT_GT(static_cast<long double>(got), truth - 1.0L) << i;
    }
  }
}

TEST(SpheresApart, ProvenOnlyWhenTrue) {
  std::mt19937_64 rng(6);
  std::uniform_int_distribution<std::int32_t> small(-3000000, 3000000);
  std::uniform_int_distribution<std::int32_t> any(kMin, kMax);
  std::uniform_int_distribution<std::int32_t> radius(-10, 2000000);
  int proven = 0, refused = 0;
  for (int i = 0; i < 40000; ++i) {
    const bool wide = i % 4 == 0;
    const core::Vec3Um a{wide ? any(rng) : small(rng), small(rng), small(rng)};
    const core::Vec3Um b{small(rng), small(rng), wide ? any(rng) : small(rng)};
    const std::int32_t ra = radius(rng), rb = radius(rng);
    const std::int64_t margin = small(rng);
    const long double need = static_cast<long double>(std::max(ra, 0)) + std::max(rb, 0) + margin;
    const long double d = TrueDistance(a, b);
    if (core::SpheresApart(a, ra, b, rb, margin)) {
      ++proven;
      ASSERT_GE(d, need) << i;
    } else {
      ++refused;
      ASSERT_LT(d, need + 1e-3L) << i << ": not proven though apart (in the exact range)";
    }
  }
  EXPECT_GT(proven, 1000);
  EXPECT_GT(refused, 1000);
  EXPECT_FALSE(core::SpheresApart({0, 0, 0}, 0, {1, 0, 0}, 0, std::int64_t{1} << 50));
  EXPECT_TRUE(core::SpheresApart({0, 0, 0}, 5, {0, 0, 0}, 5, -(std::int64_t{1} << 50)));
}

TEST(LinkPairs, TriangularOrder) {
  EXPECT_EQ(core::LinkPairIndex(0, 1), 0u);
  EXPECT_EQ(core::LinkPairIndex(0, 7), 6u);
  EXPECT_EQ(core::LinkPairIndex(1, 2), 7u);
  EXPECT_EQ(core::LinkPairIndex(6, 7), 27u);
  std::uint32_t seen = 0;
  for (std::uint32_t a = 0; a < core::kMaxLinks; ++a) {
    for (std::uint32_t b = a + 1; b < core::kMaxLinks; ++b) {
      const std::uint32_t i = core::LinkPairIndex(a, b);
      ASSERT_LT(i, core::kMaxLinkPairs);
      EXPECT_EQ(seen & (1u << i), 0u) << "each pair its own bit";
      seen |= 1u << i;
      EXPECT_EQ(core::LinkPairAt(i).a, a);
      EXPECT_EQ(core::LinkPairAt(i).b, b);
    }
  }
  EXPECT_EQ(seen, (1u << 28) - 1);
  EXPECT_EQ(core::LinkPairAt(28).a, 0xFF);
  EXPECT_EQ(__builtin_popcount(core::SelfPairsAllowed(5)), 10);
  EXPECT_EQ(core::SelfPairsAllowed(5) & core::LinkPairBit(4, 5), 0u);
  EXPECT_EQ(core::SelfPairsAllowed(8), (1u << 28) - 1);
}

// ---- The sweep: a synthetic excavator, posed in double by the test. ----

using namespace synthetic_excavator;

// The true self-clearance of the configured pairs, in double.
double RefSelfClearance(const Synthetic& s, const std::vector<DPose>& poses, std::uint32_t mask) {
  double best = 1e300;
  for (std::uint32_t a = 0; a < core::kExcavatorLinkCount; ++a) {
    for (std::uint32_t b = a + 1; b < core::kExcavatorLinkCount; ++b) {
      if ((mask & core::LinkPairBit(a, b)) == 0) continue;
      for (const core::SphereUm& sa : s.spheres[a]) {
        double pa[3];
        for (int i = 0; i < 3; ++i) {
          pa[i] = poses[a].r[i][0] * sa.centre_um.x + poses[a].r[i][1] * sa.centre_um.y +
                  poses[a].r[i][2] * sa.centre_um.z + poses[a].t[i];
        }
        for (const core::SphereUm& sb : s.spheres[b]) {
          double d2 = 0;
          for (int i = 0; i < 3; ++i) {
            const double pb = poses[b].r[i][0] * sb.centre_um.x + poses[b].r[i][1] * sb.centre_um.y +
                              poses[b].r[i][2] * sb.centre_um.z + poses[b].t[i];
            d2 += (pa[i] - pb) * (pa[i] - pb);
          }
          best = std::min(best, std::sqrt(d2) - sa.radius_um - sb.radius_um);
        }
      }
    }
  }
  return best;
}

TEST(SelfClearance, RandomJointsAgainstDoubleGeometry) {
  std::mt19937_64 rng(21);
  static Synthetic s = MakeSynthetic(rng);
  static core::ClusterBounds clusters;
  static core::SelfScratch scratch;
  ASSERT_GT(core::BuildClusterBounds(s.model, clusters), 0u);
  core::BuildSelfBounds(s.model, clusters, scratch);
  core::ExcavatorParams p = test_support::TestExcavatorParams();
  p.base_position_um = {3000000, -2000000, 100000};
  p.base_heading = {0x2345678};
  // Wide joint ranges, so the bucket reaches the cab and the tracks.
  p.joint_min[core::kStick] = {static_cast<std::int32_t>(-0x6C000000)};  // about -152°
  p.joint_min[core::kBucket] = {static_cast<std::int32_t>(-0x80000000LL)};
  p.joint_max[core::kBucket] = {0x20000000};
  const std::uint32_t mask = core::LinkPairBit(core::kLinkHouse, core::kLinkBucket) |
                             core::LinkPairBit(core::kLinkTracks, core::kLinkBucket) |
                             core::LinkPairBit(core::kLinkTracks, core::kLinkStick);
  const std::int32_t threshold = 1000000;  // 1 m: many pairs near it, so the exact path is exercised
  int below = 0, contact = 0;
  for (int i = 0; i < 1200; ++i) {
    core::JointAngles q{};
    for (std::uint32_t j = 0; j < 4; ++j) {
      std::uniform_int_distribution<std::int64_t> d(p.joint_min[j].raw, p.joint_max[j].raw);
      q.q[j] = {static_cast<std::int32_t>(d(rng))};
    }
    const core::ExcavatorPoses fk = core::ForwardKinematics(p, q);
    core::WorkCounter work;
    const core::SelfClearance culled =
        core::EvaluateSelfClearance(s.model, clusters, scratch, mask, fk.link, threshold, false, work);
    core::WorkCounter exact_work;
    const core::SelfClearance exact =
        core::EvaluateSelfClearance(s.model, clusters, scratch, mask, fk.link, threshold, true, exact_work);
    const double truth = RefSelfClearance(s, RefPoses(p, q), mask);
    // Conservative: never above the true distance, on either path.
    ASSERT_LE(culled.min_um, truth) << i;
    ASSERT_LE(exact.min_um, truth) << i;
    // Tight: the exact path within the slack (and a few µm) of the truth.
    ASSERT_GE(exact.min_um, truth - core::kSelfPoseSlackUm - 40) << i;
    // Culled: exact below the threshold, at least the threshold otherwise.
    if (exact.min_um < threshold) {
      ++below;
      ASSERT_EQ(culled.min_um, exact.min_um) << i;
      ASSERT_EQ(culled.pair, exact.pair) << i;
      contact += exact.min_um < 0;
    } else {
      ASSERT_GE(culled.min_um, threshold) << i;  // a lower bound, at least T
    }
    ASSERT_LE(work.sphere_pair_tests, exact_work.sphere_pair_tests + 1000) << "culling never costs much more";
  }
  EXPECT_GT(below, 60) << "the sweep reaches the near cases";
  std::printf("sweep: %d of 1200 configurations below 1 m, %d in contact\n", below, contact);
  EXPECT_GT(contact, 10) << "and interpenetration";
}

// The work of one pass with T = k = 10 cm over the same sweep: how many
// sphere-sphere tests (bounds included) culling leaves, for the cost figures
// of docs/self-collision.md. Printed, and bounded by the exact path's count.
TEST(SelfClearance, CulledWorkPerPass) {
  std::mt19937_64 rng(21);
  static Synthetic s = MakeSynthetic(rng);
  static core::ClusterBounds clusters;
  static core::SelfScratch scratch;
  core::BuildClusterBounds(s.model, clusters);
  core::BuildSelfBounds(s.model, clusters, scratch);
  core::ExcavatorParams p = test_support::TestExcavatorParams();
  const std::uint32_t mask = core::LinkPairBit(core::kLinkHouse, core::kLinkBucket) |
                             core::LinkPairBit(core::kLinkTracks, core::kLinkBucket) |
                             core::LinkPairBit(core::kLinkTracks, core::kLinkStick);
  std::uint32_t most = 0, most_near = 0;
  std::uint64_t total = 0;
  int n = 0;
  for (int i = 0; i < 3000; ++i) {
    core::JointAngles q{};
    for (std::uint32_t j = 0; j < 4; ++j) {
      std::uniform_int_distribution<std::int64_t> d(p.joint_min[j].raw, p.joint_max[j].raw);
      q.q[j] = {static_cast<std::int32_t>(d(rng))};
    }
    const core::ExcavatorPoses fk = core::ForwardKinematics(p, q);
    core::WorkCounter work;
    const core::SelfClearance c =
        core::EvaluateSelfClearance(s.model, clusters, scratch, mask, fk.link, 100000, false, work);
    most = std::max(most, work.sphere_pair_tests);
    if (c.min_um < 300000) most_near = std::max(most_near, work.sphere_pair_tests);
    total += work.sphere_pair_tests;
    ++n;
  }
  const std::uint32_t all_pairs =
      3 * 0 + static_cast<std::uint32_t>(s.spheres[core::kLinkBucket].size() * (s.spheres[core::kLinkHouse].size() +
                                                                                s.spheres[core::kLinkTracks].size()) +
                                         s.spheres[core::kLinkStick].size() * s.spheres[core::kLinkTracks].size());
  std::printf("self pass, T = 10 cm, 3 pairs (%u sphere pairs): mean %.1f, max %u tests (max %u within 30 cm)\n",
              all_pairs, static_cast<double>(total) / n, most, most_near);
  EXPECT_LT(most, all_pairs) << "culling reads fewer pairs than all";
}

TEST(SelfClearance, NoPairsAndPairsBeyondTheModel) {
  std::mt19937_64 rng(3);
  static Synthetic s = MakeSynthetic(rng);
  static core::ClusterBounds clusters;
  static core::SelfScratch scratch;
  core::BuildClusterBounds(s.model, clusters);
  core::BuildSelfBounds(s.model, clusters, scratch);
  const core::ExcavatorPoses fk = core::ForwardKinematics(test_support::TestExcavatorParams(), core::JointAngles{});
  core::WorkCounter work;
  const core::SelfClearance none = core::EvaluateSelfClearance(s.model, clusters, scratch, 0, fk.link, 0, false, work);
  EXPECT_EQ(none.min_um, INT32_MAX);
  EXPECT_EQ(none.pair, core::kNoSelfPair);
  // Pair (4, 5): link 5 does not exist; skipped, nothing read.
  const core::SelfClearance beyond =
      core::EvaluateSelfClearance(s.model, clusters, scratch, core::LinkPairBit(4, 5), fk.link, 0, false, work);
  EXPECT_EQ(beyond.pair, core::kNoSelfPair);
  EXPECT_EQ(work.sphere_pair_tests, 0u);
}

}  // namespace
