// Cluster culling of the clearance passes (core/clearance/cluster_bounds.hpp,
// "Culling"): the bounds contain their members under any pose the
// fast path takes, culled values stay below the true distance, and on maps
// built from exact distances (what tools/site writes) every decision below
// the threshold is the exact path's: the value itself below T and the
// contact bits (the filter's decisions: host_tests/core/filter/cluster_filter_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/clearance/clearance.hpp"
#include "core/clearance/cluster_bounds.hpp"
#include "core/clearance/evaluator.hpp"
#include "core/fixed/angle.hpp"
#include "host_tests/core/clearance/cluster_scene.hpp"

namespace {

using cluster_test::MakeWorld;
using cluster_test::Model;
using cluster_test::RandomLink;
using cluster_test::RandomMachine;
using cluster_test::RandomPose;
using cluster_test::TrueClearance;
using cluster_test::Uniform;
using cluster_test::World;
using core::ClusterBounds;
using core::SphereUm;
using core::Vec3Um;
using core::WorkCounter;

double Dist(const Vec3Um& a, const Vec3Um& b) {
  return std::hypot(static_cast<double>(a.x) - b.x, static_cast<double>(a.y) - b.y, static_cast<double>(a.z) - b.z);
}

TEST(ClusterBounds, ContainTheirMembersUnderRandomPoses) {
  std::mt19937_64 rng(0xC1u);
  for (int trial = 0; trial < 200; ++trial) {
    Model m;
    const int links = 1 + trial % 5;
    for (int l = 0; l < links; ++l) {
      const std::size_t n = static_cast<std::size_t>(Uniform(rng, 0, 120));
      const std::int32_t extent = Uniform(rng, 1, 4'000'000);
      m.links.push_back(RandomLink(rng, n, extent, Uniform(rng, 1, 600'000)));
    }
    if (trial % 7 == 0) std::shuffle(m.links[0].begin(), m.links[0].end(), rng);  // any order
    const core::ManipulatorModel model = m.View();
    ClusterBounds c{};
    const std::uint32_t built = core::BuildClusterBounds(model, c);
    ASSERT_EQ(built, core::ClusterCount(model));
    std::uint32_t next = 0;
    for (std::uint32_t l = 0; l < model.link_count; ++l) {
      const std::uint32_t n = model.links[l].sphere_count;
      ASSERT_EQ(c.count[l], (n + core::kClusterSize - 1) / core::kClusterSize) << "link " << l;
      ASSERT_EQ(c.first[l], next);
      next += c.count[l];
      const core::PoseUm pose = RandomPose(rng, {0, 0, 0}, 100'000'000);
      for (std::uint32_t b = 0; b < c.count[l]; ++b) {
        const SphereUm& bound = c.bound[c.first[l] + b];
        const Vec3Um posed_b = core::Apply(pose, bound.centre_um);
        for (std::uint32_t s = b * core::kClusterSize; s < std::min(n, (b + 1) * core::kClusterSize); ++s) {
          const SphereUm& member = model.links[l].spheres[s];
          // In the link frame, with the slack, and posed (the rounded centres).
          EXPECT_LE(Dist(member.centre_um, bound.centre_um) + member.radius_um, bound.radius_um - 3.0);
          EXPECT_LT(Dist(core::Apply(pose, member.centre_um), posed_b) + member.radius_um, bound.radius_um);
        }
      }
    }
  }
}

TEST(ClusterBounds, LinksTheyCannotBoundAreLeftExact) {
  // Members 2^31 µm apart: no 64-bit norm; the link gets no clusters.
  const std::vector<SphereUm> far = {{{INT32_MIN + 10, 0, 0}, 1000}, {{INT32_MAX - 10, 0, 0}, 1000}};
  const std::vector<SphereUm> near = {{{0, 0, 0}, 1000}, {{5000, 0, 0}, 1000}};
  core::ManipulatorModel model{};
  model.links[0] = {far.data(), 2, core::LinkMode::kSticky};
  model.links[1] = {near.data(), 2, core::LinkMode::kSticky};
  model.link_count = 2;
  ClusterBounds c{};
  EXPECT_EQ(core::BuildClusterBounds(model, c), 1u);
  EXPECT_EQ(c.count[0], 0u);
  EXPECT_EQ(c.count[1], 1u);
  EXPECT_EQ(c.first[1], 0u);
}

TEST(ClusterCulling, ValuesBelowThresholdAreExactAndContactsIdentical) {
  const World w = MakeWorld();
  std::mt19937_64 rng(0xC2u);
  std::uint64_t exact_reads = 0, culled_reads = 0;
  int below = 0, above = 0, culled_links = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Model m = RandomMachine(rng);
    const core::ManipulatorModel model = m.View();
    ClusterBounds c{};
    core::BuildClusterBounds(model, c);
    const std::int32_t t = Uniform(rng, -200'000, 1'500'000);
    const std::int32_t mark = trial % 3 == 0 ? t : Uniform(rng, -300'000, t);
    for (std::uint32_t l = 0; l < model.link_count; ++l) {
      const core::PoseUm pose = RandomPose(rng, w.centre_um, 2'500'000);
      const core::LinkModel& link = model.links[l];
      std::uint32_t bits_exact[core::kMaxSpheres / 32] = {};
      std::uint32_t bits_culled[core::kMaxSpheres / 32] = {};
      core::SphereMarks marks_exact{mark, bits_exact, 0}, marks_culled{mark, bits_culled, 0};
      WorkCounter we, wc;
      const std::int32_t exact = core::EvaluateLinkClearance(w.view, link, pose, we, marks_exact);
      const std::int32_t v = core::EvaluateLinkClearanceCulled(w.view, link, c, l, pose, t, wc, marks_culled);
      exact_reads += we.voxel_reads;
      culled_reads += wc.voxel_reads;
      culled_links += v != exact;
      EXPECT_LE(v, exact);  // a minimum over fewer, lower-bounding terms
      if (v < t) {
        ++below;
        EXPECT_EQ(v, exact) << "trial " << trial << " link " << l;
      } else {
        ++above;
        EXPECT_GE(exact, t) << "trial " << trial << " link " << l;
      }
      EXPECT_EQ(marks_culled.count, marks_exact.count);
      for (std::uint32_t i = 0; i < core::kMaxSpheres / 32; ++i) ASSERT_EQ(bits_culled[i], bits_exact[i]) << i;
      // Without marking: the same value.
      WorkCounter w2;
      EXPECT_EQ(core::EvaluateLinkClearanceCulled(w.view, link, c, l, pose, std::max(t, mark), w2), v);
      EXPECT_LE(wc.voxel_reads, link.sphere_count + c.count[l]);
    }
    // The whole-model form against the per-link one.
    std::vector<core::PoseUm> poses(core::kMaxLinks, RandomPose(rng, w.centre_um, 2'500'000));
    core::ClearanceReport exact{}, culled{};
    WorkCounter we, wc;
    core::EvaluateClearance(w.view, model, poses.data(), exact, we);
    core::ClearanceEvaluator(w.view, model, core::ClearancePath::kCulled).Manipulator(poses.data(), t, culled, wc);
    for (std::uint32_t l = 0; l < core::kMaxLinks; ++l) {
      if (culled.link_um[l] < t) {
        EXPECT_EQ(culled.link_um[l], exact.link_um[l]);
      } else {
        EXPECT_GE(exact.link_um[l], t);
      }
    }
    if (culled.manipulator_um < t) {
      EXPECT_EQ(culled.manipulator_um, exact.manipulator_um);
    } else {
      EXPECT_GE(exact.manipulator_um, t);
    }
  }
  // Both branches were exercised, and culling happened.
  EXPECT_GT(below, 100);
  EXPECT_GT(above, 100);
  EXPECT_GT(culled_links, 100);
  EXPECT_LT(culled_reads, exact_reads);
  std::printf("culling: %d links below T, %d above, %d reported a cluster bound; reads %llu culled vs %llu exact\n",
              below, above, culled_links, static_cast<unsigned long long>(culled_reads),
              static_cast<unsigned long long>(exact_reads));
}

TEST(ClusterCulling, NeverAboveTheTrueDistanceEvenWithLowCodes) {
  // Codes deliberately below floor(d / δ) (still within the map contract):
  // exactness below T may be lost, safety may not.
  World w = MakeWorld();
  std::mt19937_64 rng(0xC3u);
  for (auto& code : w.map.codes) {
    const int lowered = static_cast<int>(code) - Uniform(rng, 0, 40);
    code = static_cast<std::uint8_t>(std::max(0, lowered));
  }
  w.view = w.map.View();
  int culled_links = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Model m = RandomMachine(rng);
    const core::ManipulatorModel model = m.View();
    ClusterBounds c{};
    core::BuildClusterBounds(model, c);
    const std::int32_t t = Uniform(rng, -100'000, 600'000);
    for (std::uint32_t l = 0; l < model.link_count; ++l) {
      const core::PoseUm pose = RandomPose(rng, w.centre_um, 2'500'000);
      const core::LinkModel& link = model.links[l];
      WorkCounter we, wc;
      const std::int32_t exact = core::EvaluateLinkClearance(w.view, link, pose, we);
      const std::int32_t v = core::EvaluateLinkClearanceCulled(w.view, link, c, l, pose, t, wc);
      culled_links += v != exact;
      double truth = 1e300;
      for (std::uint32_t s = 0; s < link.sphere_count; ++s) {
        const Vec3Um p = core::Apply(pose, link.spheres[s].centre_um);
        truth = std::min(truth, TrueClearance(w, p, link.spheres[s].radius_um));
      }
      // Every sphere of the link is at least v from the obstacles.
      if (v != core::kOutsideMapClearanceUm) {
        EXPECT_LE(v, truth) << "trial " << trial << " link " << l;
      }
    }
  }
  EXPECT_GT(culled_links, 100);
}

TEST(ClusterCulling, FarFromObstaclesOneReadPerCluster) {
  // 160 spheres in a 1 m blob, 4 m from the nearest obstacle.
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{0, 0, -1}, 0.0});  // z <= 0
  const ref::OwnedMap map = ref::BuildMap(scene, {60, 60, 60, {0, 0, 0}, 150000, 20000});
  const core::VoxelMapView view = map.View();
  std::mt19937_64 rng(0xC4u);
  Model m;
  m.links.push_back(RandomLink(rng, 160, 500'000, 100'000));
  const core::ManipulatorModel model = m.View();
  ClusterBounds c{};
  ASSERT_EQ(core::BuildClusterBounds(model, c), 10u);
  core::PoseUm pose = core::kIdentityPose;
  pose.translation_um = {4'500'000, 4'500'000, 4'000'000};
  WorkCounter exact, culled;
  const std::int32_t e = core::EvaluateLinkClearance(view, model.links[0], pose, exact);
  const std::int32_t v = core::EvaluateLinkClearanceCulled(view, model.links[0], c, 0, pose, 100'000, culled);
  EXPECT_EQ(exact.voxel_reads, 160u);
  EXPECT_EQ(culled.voxel_reads, 10u);
  EXPECT_GE(v, 100'000);
  EXPECT_LE(v, e);
  // Near the floor every cluster is read and most members too.
  pose.translation_um.z = 300'000;
  WorkCounter near_exact, near_culled;
  const std::int32_t e2 = core::EvaluateLinkClearance(view, model.links[0], pose, near_exact);
  const std::int32_t v2 = core::EvaluateLinkClearanceCulled(view, model.links[0], c, 0, pose, 100'000, near_culled);
  EXPECT_LT(e2, 100'000);
  EXPECT_EQ(v2, e2);
  EXPECT_GT(near_culled.voxel_reads, 10u);
  EXPECT_LE(near_culled.voxel_reads, 170u);
}

TEST(ClusterCulling, MismatchedTablesFallBackToExact) {
  const World w = MakeWorld();
  std::mt19937_64 rng(0xC5u);
  const Model a = RandomMachine(rng);
  Model b = a;  // the same spheres in other storage: not the table the bounds were built for
  ClusterBounds c{};
  core::BuildClusterBounds(a.View(), c);
  const core::ManipulatorModel model_b = b.View();
  for (int trial = 0; trial < 50; ++trial) {
    const core::PoseUm pose = RandomPose(rng, w.centre_um, 2'500'000);
    for (std::uint32_t l = 0; l < model_b.link_count; ++l) {
      WorkCounter we, wc;
      EXPECT_EQ(core::EvaluateLinkClearanceCulled(w.view, model_b.links[l], c, l, pose, 0, wc),
                core::EvaluateLinkClearance(w.view, model_b.links[l], pose, we));
      EXPECT_EQ(wc.voxel_reads, we.voxel_reads);
    }
    // A link index beyond the table.
    WorkCounter we, wc;
    EXPECT_EQ(core::EvaluateLinkClearanceCulled(w.view, model_b.links[0], c, 7, pose, 0, wc),
              core::EvaluateLinkClearance(w.view, model_b.links[0], pose, we));
  }
}

}  // namespace
