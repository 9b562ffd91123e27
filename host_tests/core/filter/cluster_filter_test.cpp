// The filter on a culled evaluator (core::ClearancePath::kCulled) against
// the exact filter: on exact-distance maps every decision is the same (outcome,
// filtered command, Λ, contact count).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "core/filter/filter.hpp"
#include "host_tests/core/clearance/cluster_scene.hpp"

namespace {

using cluster_test::MakeWorld;
using cluster_test::Model;
using cluster_test::RandomMachine;
using cluster_test::RandomPose;
using cluster_test::Uniform;
using cluster_test::World;
using core::Vec3Um;

// The filter with and without cluster bounds, on random machines, poses and
// commands near the obstacles, under both slide rules: every decision identical.
TEST(ClusterFilter, DecisionsIdenticalWithAndWithoutClusters) {
  const World w = MakeWorld(100000, 10000);
  std::mt19937_64 rng(0xC6u);
  int slid = 0, stuck = 0, free_ = 0, other = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Model m = RandomMachine(rng, 700'000, 150'000);
    const core::ManipulatorModel model = m.View();
    std::vector<core::PoseUm> poses(core::kMaxLinks, core::kIdentityPose);
    for (std::uint32_t l = 0; l < model.link_count; ++l) {
      poses[l] = RandomPose(rng, {1'000'000, 1'000'000, 2'600'000}, 600'000);
      poses[l].rotation = trial % 2 ? core::kIdentityQ30 : poses[l].rotation;
    }
    // The slippery bucket (last link) or a sticky link, near the floor.
    const std::uint32_t link = trial % 3 == 0 ? 0 : model.link_count - 1;
    poses[link].translation_um.z = Uniform(rng, 1'400'000, 2'000'000);
    const Vec3Um command{Uniform(rng, -60'000, 60'000), Uniform(rng, -60'000, 60'000), Uniform(rng, -90'000, 20'000)};
    const std::int32_t k = Uniform(rng, 20'000, 400'000);
    {
      core::TranslateOneLink motion{poses.data(), model.link_count, link};
      const core::PoseProvider provider(motion);
      // Both slide rules: odd trials the tangent rule (its extra candidates and re-checks).
      const core::SlideRule rule = (trial / 2) % 2 ? core::SlideRule::kMaskThenTangent : core::SlideRule::kPaperMask;
      const core::FilterSettings settings{k, link, rule};
      core::ClearanceEvaluator exact(w.view, model, core::ClearancePath::kExact);
      core::ClearanceEvaluator culled(w.view, model, core::ClearancePath::kCulled);
      core::FilterWorkspace ws_exact{}, ws_culled{};
      const core::FilterResult e = core::FilterCommand(exact, poses.data(), command, settings, provider, ws_exact);
      const core::FilterResult v = core::FilterCommand(culled, poses.data(), command, settings, provider, ws_culled);
      ASSERT_EQ(v.outcome, e.outcome) << "trial " << trial;
      EXPECT_EQ(v.command_um, e.command_um) << "trial " << trial;
      EXPECT_EQ(v.rotation_passed, e.rotation_passed);
      EXPECT_EQ(v.lambda.x, e.lambda.x);
      EXPECT_EQ(v.lambda.y, e.lambda.y);
      EXPECT_EQ(v.lambda.z, e.lambda.z);
      EXPECT_EQ(v.contact_spheres, e.contact_spheres);
      // The current pass is culled too: exact below k, both at or above it otherwise.
      if (v.current.manipulator_um < k) {
        EXPECT_EQ(v.current.manipulator_um, e.current.manipulator_um);
      } else {
        EXPECT_GE(e.current.manipulator_um, k);
      }
      if (v.accepted.manipulator_um < k) {
        EXPECT_EQ(v.accepted.manipulator_um, e.accepted.manipulator_um);
      } else {
        EXPECT_GE(e.accepted.manipulator_um, k);
      }
      // Culled passes: current, candidate and up to 1 (paper) or 3 (tangent) re-checks.
      EXPECT_LE(v.voxel_reads, e.voxel_reads + 5 * core::ClusterCount(model));
      switch (e.outcome) {
        case core::FilterOutcome::kSlid:
        case core::FilterOutcome::kSlidTangent:
        case core::FilterOutcome::kClimbed: ++slid; break;
        case core::FilterOutcome::kStuck: ++stuck; break;
        case core::FilterOutcome::kFree: ++free_; break;
        default: ++other;
      }
    }
  }
  std::printf("filter outcomes: %d free, %d stuck, %d slid, %d other\n", free_, stuck, slid, other);
  EXPECT_GT(slid, 20);
  EXPECT_GT(stuck, 20);
  EXPECT_GT(free_, 20);
}

}  // namespace
