// The cycle's work budget in the filter (core/cycle/work_budget.hpp): a
// decision the budget defers, continued call after call with the same
// inputs, is exactly the unbudgeted decision; no call works more than its
// limit plus one cluster; and a partial pass never lets a command through.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>

#include "core/clearance/cluster_bounds.hpp"
#include "host_tests/core/filter/filter_rig.hpp"

namespace {

using core::FilterOutcome;
using core::LinkMode;
using core::SlideRule;
using core::Vec3Um;
using filter_test::Rig;

// One cluster read and its 16 spheres: the most a culled pass works past
// the point where it checks the budget.
constexpr std::uint64_t kClusterOvershoot = (1 + core::kClusterSize) * core::kWorkPerSphereRead;

struct Continued {
  core::FilterResult last{};
  int calls = 0;
  std::uint64_t most_units = 0;  // the most work any one call did
};

// The filter at the rig's poses, continued with the same inputs until it
// decides, as the controller does while it holds (at most 16 calls).
Continued FilterWithin(Rig& rig, core::ClearanceEvaluator& clearance, const Vec3Um& command_um,
                       const core::FilterSettings& settings) {
  const core::ManipulatorModel model = rig.Model();
  const std::vector<core::PoseUm> poses = rig.Poses();
  core::TranslateOneLink motion{poses.data(), model.link_count, settings.commanded_link};
  const core::PoseProvider provider(motion);
  core::ClearanceReport current{};
  core::WorkCounter unlimited;
  clearance.Manipulator(poses.data(), settings.k_um, current, unlimited);
  core::FilterProgress progress{};
  Continued c;
  while (c.calls < 16) {
    ++c.calls;
    c.last = core::FilterCommand(clearance, poses.data(), &current, command_um, settings, provider, rig.workspace(),
                                 progress);
    c.most_units = std::max(c.most_units, c.last.work_units);
    if (c.last.outcome != FilterOutcome::kDeferred) break;
    EXPECT_EQ(c.last.command_um, (Vec3Um{0, 0, 0}));  // a deferral never moves
  }
  return c;
}

// The largest single step of the rig's one-link model: a pass with its
// pose, or Λ over every sphere (MinCycleWorkBudget's rule).
std::uint64_t LargestStep(const core::ManipulatorModel& model) {
  return std::max<std::uint64_t>(
      (model.TotalSpheres() + core::ClusterCount(model)) * core::kWorkPerSphereRead + core::kWorkPerPose,
      8 * model.TotalSpheres() * core::kWorkPerNeighbourRead);
}

TEST(WorkBudget, AContinuedDecisionIsTheUnbudgetedOneWithinItsLimit) {
  std::mt19937_64 rng(0xb0d6e7);
  std::map<int, int> calls_seen;
  int deferred_decisions = 0;
  for (int trial = 0; trial < 120; ++trial) {
    Rig rig(ref::BuildMap(filter_test::RandomBalls(rng), filter_test::StandardGrid()));
    // Up to three clusters, so that passes stop between clusters too.
    const std::vector<core::SphereUm> spheres = filter_test::RandomSpheres(rng, 40);
    const Vec3Um origin = filter_test::RandomOrigin(rng);
    const std::uint32_t link = rig.AddLink(spheres, LinkMode::kSlippery, origin);
    const core::ManipulatorModel model = rig.Model();
    const std::int32_t k = static_cast<std::int32_t>(50000 + rng() % 200000);
    const SlideRule slide = trial % 4 == 0 ? SlideRule::kPaperMask : SlideRule::kMaskThenTangent;
    // The smallest budget that guarantees progress, or a little more.
    const std::uint64_t limit = LargestStep(model) + (rng() % 40) * core::kWorkPerSphereRead;
    for (int call = 0; call < 40; ++call) {
      const Vec3Um cmd{static_cast<std::int32_t>(rng() % 60001) - 30000,
                       static_cast<std::int32_t>(rng() % 60001) - 30000,
                       static_cast<std::int32_t>(rng() % 60001) - 30000};
      core::ClearanceEvaluator whole(rig.map(), model, core::ClearancePath::kCulledMemo);
      const Continued unbudgeted = FilterWithin(rig, whole, cmd, {k, link, slide, 0});
      ASSERT_EQ(unbudgeted.calls, 1);
      core::ClearanceEvaluator budgeted(rig.map(), model, core::ClearancePath::kCulledMemo);
      const Continued b = FilterWithin(rig, budgeted, cmd, {k, link, slide, 0, limit});
      const core::FilterResult& u = unbudgeted.last;
      ASSERT_NE(b.last.outcome, FilterOutcome::kDeferred) << "no decision within 16 calls";
      // Band, candidate, Λ, the normals and four re-checks: at most 7 in the filter.
      ASSERT_LE(b.calls, 7);
      ASSERT_EQ(b.last.outcome, u.outcome) << core::FilterOutcomeName(u.outcome) << " trial " << trial;
      ASSERT_EQ(b.last.command_um, u.command_um);
      ASSERT_EQ(b.last.accepted.manipulator_um, u.accepted.manipulator_um);
      ASSERT_EQ(b.last.lambda, u.lambda);
      ASSERT_LE(b.most_units, limit + kClusterOvershoot);
      ++calls_seen[b.calls];
      deferred_decisions += b.calls > 1 ? 1 : 0;
      if (core::Moves(u.outcome)) rig.Move(link, u.command_um);
    }
  }
  for (const auto& [calls, n] : calls_seen) std::printf(" %d call(s): %d", calls, n);
  std::printf("\n");
  // The sweep must reach decisions the budget splits, or it proves nothing.
  EXPECT_GT(deferred_decisions, 100);
}

// With a limit of one pose and one cluster a culled pass stops after its
// first cluster (the link has three, none culled at this distance): the command into the obstacle, and the free one alike, are
// deferred, never passed on a partial pass.
TEST(WorkBudget, APartialPassPassesNothing) {
  ref::Scene scene;
  scene.Add(ref::Ball{{2.0e6, 2.0e6, 2.0e6}, 5.0e5});
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  std::vector<core::SphereUm> spheres;
  for (int s = 0; s < 40; ++s) spheres.push_back({{s * 5000 - 100000, 0, 0}, 30000});
  const std::uint32_t link = rig.AddLink(spheres, LinkMode::kSlippery, filter_test::PointM(2.0, 2.0, 2.75));
  const core::ManipulatorModel model = rig.Model();
  for (const Vec3Um cmd : {Vec3Um{0, 0, -20000}, Vec3Um{0, 0, 20000}}) {
    core::ClearanceEvaluator clearance(rig.map(), model, core::ClearancePath::kCulledMemo);
    const std::vector<core::PoseUm> poses = rig.Poses();
    core::TranslateOneLink motion{poses.data(), model.link_count, link};
    const core::PoseProvider provider(motion);
    core::ClearanceReport current{};
    core::WorkCounter unlimited;
    clearance.Manipulator(poses.data(), 100000, current, unlimited);
    core::FilterProgress progress{};
    const core::FilterResult r =
        core::FilterCommand(clearance, poses.data(), &current, cmd,
                            {100000, link, SlideRule::kMaskThenTangent, 0, core::kWorkPerPose + kClusterOvershoot + 1},
                            provider, rig.workspace(), progress);
    EXPECT_EQ(r.outcome, FilterOutcome::kDeferred);
    EXPECT_EQ(r.command_um, (Vec3Um{0, 0, 0}));
    EXPECT_EQ(progress.stage, core::FilterStage::kStart);
    EXPECT_EQ(r.voxel_reads, 1 + core::kClusterSize);
    // The partial link was not remembered: the next unlimited pass reads it
    // again and finds the true value.
    core::WorkCounter again;
    core::ClearanceReport whole{};
    std::vector<core::PoseUm> moved = poses;
    moved[link].translation_um = core::Add(moved[link].translation_um, cmd);
    clearance.Manipulator(moved.data(), 100000, whole, again);
    core::ClearanceEvaluator fresh(rig.map(), model, core::ClearancePath::kCulled);
    core::WorkCounter fresh_work;
    core::ClearanceReport expected{};
    fresh.Manipulator(moved.data(), 100000, expected, fresh_work);
    EXPECT_EQ(whole.manipulator_um, expected.manipulator_um);
  }
}

}  // namespace
