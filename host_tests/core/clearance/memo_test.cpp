// The per-link memo of culled clearance values (core/clearance/link_memo.hpp,
// through the evaluator's kCulledMemo path): the same report bit for bit as without it, and no
// reads for a link whose pose and threshold did not change.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/clearance/evaluator.hpp"
#include "host_tests/core/filter/filter_rig.hpp"

namespace {

using core::Vec3Um;

TEST(LinkClearanceMemo, SameValuesAndNoReadsForUnmovedLinks) {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{0, 0, -1}, -1.0e6});  // floor at 1 m
  scene.Add(ref::Box{{2.5e6, 0, 0}, {4.0e6, 4.0e6, 3.0e6}});
  filter_test::Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  std::mt19937_64 rng(0x3e3);
  auto uniform = [&](std::int32_t lo, std::int32_t hi) {
    return lo + static_cast<std::int32_t>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
  };
  for (int l = 0; l < 4; ++l) {
    std::vector<core::SphereUm> spheres(40);
    for (auto& s : spheres)
      s = {{uniform(-300000, 300000), uniform(-300000, 300000), uniform(-300000, 300000)}, uniform(20000, 80000)};
    rig.AddLink(spheres, core::LinkMode::kSticky,
                {uniform(800000, 3200000), uniform(800000, 3200000), uniform(1200000, 3000000)});
  }
  const core::ManipulatorModel model = rig.Model();
  core::ClearanceEvaluator culled(rig.map(), model, core::ClearancePath::kCulled);
  core::ClearanceEvaluator memo(rig.map(), model, core::ClearancePath::kCulledMemo);
  std::vector<core::PoseUm> poses = rig.Poses();
  int reused_links = 0;
  for (int step = 0; step < 400; ++step) {
    // Move one random link, or none (every fourth step).
    if (step % 4 != 0) {
      const std::size_t l = rng() % model.link_count;
      poses[l].translation_um =
          core::Add(poses[l].translation_um, {uniform(-40000, 40000), uniform(-40000, 40000), uniform(-40000, 40000)});
    }
    const std::int32_t threshold = step % 7 == 0 ? 200000 : 50000;
    core::ClearanceReport plain{}, memoised{};
    core::WorkCounter plain_work, memo_work;
    culled.Manipulator(poses.data(), threshold, plain, plain_work);
    memo.Manipulator(poses.data(), threshold, memoised, memo_work);
    ASSERT_EQ(memoised.manipulator_um, plain.manipulator_um) << step;
    for (std::uint32_t l = 0; l < core::kMaxLinks; ++l) ASSERT_EQ(memoised.link_um[l], plain.link_um[l]) << step;
    ASSERT_LE(memo_work.voxel_reads, plain_work.voxel_reads);
    if (memo_work.voxel_reads < plain_work.voxel_reads) ++reused_links;
    // Asked again at once: nothing moved, nothing is read.
    core::WorkCounter again;
    memo.Manipulator(poses.data(), threshold, memoised, again);
    ASSERT_EQ(again.voxel_reads, 0u) << step;
    ASSERT_EQ(memoised.manipulator_um, plain.manipulator_um);
  }
  EXPECT_GT(reused_links, 250);  // most steps move at most one of four links at one threshold
}

}  // namespace
