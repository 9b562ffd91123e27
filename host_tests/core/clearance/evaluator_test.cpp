// core::ClearanceEvaluator (core/clearance/evaluator.hpp): each path gives
// what the function it stands for gives, bit for bit and read for read; the
// marked form never goes through the memo; links beyond the model and
// contact spheres outside the map or beyond the capacity are refused by
// value. And ManipulatorModel::LinkCount() keeps every loop inside links[].
#include "core/clearance/evaluator.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "host_tests/core/clearance/cluster_scene.hpp"

namespace {

using cluster_test::MakeWorld;
using cluster_test::Model;
using cluster_test::RandomMachine;
using cluster_test::RandomPose;
using cluster_test::Uniform;
using cluster_test::World;
using core::ClearanceEvaluator;
using core::ClearancePath;
using core::WorkCounter;

TEST(ClearanceEvaluator, EachPathAsTheFunctionItStandsFor) {
  const World w = MakeWorld();
  std::mt19937_64 rng(0xE7A1u);
  for (int trial = 0; trial < 100; ++trial) {
    const Model m = RandomMachine(rng);
    const core::ManipulatorModel model = m.View();
    core::ClusterBounds clusters{};
    core::BuildClusterBounds(model, clusters);
    ClearanceEvaluator exact(w.view, model, ClearancePath::kExact);
    ClearanceEvaluator culled(w.view, model, ClearancePath::kCulled);
    ClearanceEvaluator memo(w.view, model, ClearancePath::kCulledMemo);
    std::vector<core::PoseUm> poses(core::kMaxLinks, core::kIdentityPose);
    for (std::uint32_t l = 0; l < model.link_count; ++l) poses[l] = RandomPose(rng, w.centre_um, 2'500'000);
    const std::int32_t t = Uniform(rng, -200'000, 1'500'000);

    core::ClearanceReport want{}, got{};
    WorkCounter want_work, got_work;
    core::EvaluateClearance(w.view, model, poses.data(), want, want_work);
    exact.Manipulator(poses.data(), t, got, got_work);
    ASSERT_EQ(got.manipulator_um, want.manipulator_um) << trial;
    for (std::uint32_t l = 0; l < core::kMaxLinks; ++l) ASSERT_EQ(got.link_um[l], want.link_um[l]) << trial;
    ASSERT_EQ(got_work.voxel_reads, want_work.voxel_reads) << trial;

    for (std::uint32_t l = 0; l < model.link_count; ++l) {
      WorkCounter we, wc, wm;
      const std::int32_t v = core::EvaluateLinkClearanceCulled(w.view, model.links[l], clusters, l, poses[l], t, wc);
      EXPECT_EQ(culled.Link(l, poses[l], t, we), v) << trial;
      EXPECT_EQ(we.voxel_reads, wc.voxel_reads) << trial;
      EXPECT_EQ(memo.Link(l, poses[l], t, wm), v) << trial;  // first ask: read
      EXPECT_EQ(wm.voxel_reads, wc.voxel_reads) << trial;

      // Marked: exactly the culled function's marks, reading again
      // although the memo holds this pose and threshold.
      const std::int32_t mark = Uniform(rng, -300'000, t);
      std::vector<std::uint32_t> bits_want(core::kMaxSpheres / 32), bits_got(core::kMaxSpheres / 32);
      core::SphereMarks marks_want{mark, bits_want.data(), 0}, marks_got{mark, bits_got.data(), 0};
      WorkCounter ww, wg;
      const std::int32_t mv =
          core::EvaluateLinkClearanceCulled(w.view, model.links[l], clusters, l, poses[l], t, ww, marks_want);
      EXPECT_EQ(memo.Link(l, poses[l], t, wg, marks_got), mv) << trial;
      EXPECT_EQ(wg.voxel_reads, ww.voxel_reads) << trial;
      EXPECT_EQ(marks_got.count, marks_want.count) << trial;
      EXPECT_EQ(bits_got, bits_want) << trial;
    }
  }
}

TEST(ClearanceEvaluator, RefusesWhatTheModelDoesNotHave) {
  const World w = MakeWorld();
  std::mt19937_64 rng(0xE7A2u);
  const Model m = RandomMachine(rng);
  const core::ManipulatorModel model = m.View();
  ClearanceEvaluator e(w.view, model, ClearancePath::kCulledMemo);
  const core::PoseUm pose = RandomPose(rng, w.centre_um, 2'500'000);
  WorkCounter work;
  EXPECT_EQ(e.Link(model.link_count, pose, 0, work), INT32_MAX);
  std::uint32_t bits[core::kMaxSpheres / 32] = {};
  core::SphereMarks marks{0, bits, 0};
  EXPECT_EQ(e.Link(core::kMaxLinks, pose, 0, work, marks), INT32_MAX);
  EXPECT_EQ(work.voxel_reads, 0u);
  EXPECT_EQ(marks.count, 0u);
  core::VoxelIndex out[4];
  std::uint32_t located = 7;
  EXPECT_EQ(e.LocateContacts(model.link_count, pose, bits, out, 4, located), core::Status::kFailedPrecondition);
  EXPECT_EQ(located, 0u);
}

TEST(ClearanceEvaluator, LocatesContactsOrSaysWhyNot) {
  // One link of three spheres in a 4 x 4 x 4 map of 10 cm voxels.
  std::vector<std::uint8_t> codes(4 * 4 * 4, 100);
  const auto map = core::VoxelMapView::Create({4, 4, 4, {0, 0, 0}, 100000, 10000}, codes.data(), codes.size());
  ASSERT_TRUE(map.ok());
  const core::SphereUm spheres[] = {
      {{50000, 50000, 50000}, 1000}, {{150000, 50000, 50000}, 1000}, {{350000, 250000, 50000}, 1000}};
  core::ManipulatorModel model{};
  model.links[0] = {spheres, 3, core::LinkMode::kSlippery};
  model.link_count = 1;
  const ClearanceEvaluator e(map.value(), model, ClearancePath::kExact);
  core::VoxelIndex out[3];
  std::uint32_t located = 0;

  const std::uint32_t all = 0b111;
  EXPECT_EQ(e.LocateContacts(0, core::kIdentityPose, &all, out, 3, located), core::Status::kOk);
  ASSERT_EQ(located, 3u);
  EXPECT_EQ(out[1].i, 1u);
  EXPECT_EQ(out[2].i, 3u);
  EXPECT_EQ(out[2].j, 2u);

  const std::uint32_t two = 0b101;  // only the marked ones, in sphere order
  EXPECT_EQ(e.LocateContacts(0, core::kIdentityPose, &two, out, 3, located), core::Status::kOk);
  ASSERT_EQ(located, 2u);
  EXPECT_EQ(out[1].i, 3u);

  EXPECT_EQ(e.LocateContacts(0, core::kIdentityPose, &all, out, 2, located), core::Status::kResourceExhausted);
  EXPECT_EQ(located, 2u);

  core::PoseUm shifted = core::kIdentityPose;
  shifted.translation_um = {100000, 0, 0};  // the third sphere leaves the map
  EXPECT_EQ(e.LocateContacts(0, shifted, &all, out, 3, located), core::Status::kOutOfRange);
  EXPECT_EQ(located, 2u);
}

TEST(ClearanceEvaluator, LocatesTheMarksOfEveryWordInOrderAndNoneBeyondTheLink) {
  // 70 spheres, sphere s in voxel (s % 8, s / 8 % 8, 0): three words of marks.
  std::vector<std::uint8_t> codes(8 * 8 * 2, 100);
  const auto map = core::VoxelMapView::Create({8, 8, 2, {0, 0, 0}, 100000, 10000}, codes.data(), codes.size());
  ASSERT_TRUE(map.ok());
  std::vector<core::SphereUm> spheres;
  for (std::int32_t s = 0; s < 70; ++s)
    spheres.push_back({{50000 + 100000 * (s % 8), 50000 + 100000 * (s / 8 % 8), 50000}, 1000});
  core::ManipulatorModel model{};
  model.links[0] = {spheres.data(), 70, core::LinkMode::kSlippery};
  model.link_count = 1;
  const ClearanceEvaluator e(map.value(), model, ClearancePath::kExact);
  const std::uint32_t marked[] = {0, 31, 32, 45, 64, 69};
  std::uint32_t bits[3] = {0, 0, 0};
  for (const std::uint32_t s : marked) bits[s / 32] |= std::uint32_t{1} << (s % 32);
  bits[2] |= std::uint32_t{1} << 6;  // sphere 70: past the link's end, never located
  core::VoxelIndex out[8];
  std::uint32_t located = 0;
  ASSERT_EQ(e.LocateContacts(0, core::kIdentityPose, bits, out, 8, located), core::Status::kOk);
  ASSERT_EQ(located, 6u);
  for (std::uint32_t n = 0; n < 6; ++n) {
    EXPECT_EQ(out[n].i, marked[n] % 8) << n;
    EXPECT_EQ(out[n].j, marked[n] / 8 % 8) << n;
  }
}

TEST(ManipulatorModel, LinkCountNeverExceedsTheArrays) {
  std::vector<std::uint8_t> codes(4 * 4 * 4, 100);
  const auto map = core::VoxelMapView::Create({4, 4, 4, {0, 0, 0}, 100000, 10000}, codes.data(), codes.size());
  ASSERT_TRUE(map.ok());
  const core::SphereUm one[] = {{{50000, 50000, 50000}, 1000}};
  core::ManipulatorModel model{};
  for (auto& link : model.links) link = {one, 1, core::LinkMode::kSticky};
  model.link_count = core::kMaxLinks + 5;  // claimed by a hand-built model
  EXPECT_EQ(model.LinkCount(), core::kMaxLinks);
  EXPECT_EQ(model.TotalSpheres(), core::kMaxLinks);
  EXPECT_EQ(core::ClusterCount(model), core::kMaxLinks);
  const core::PoseUm poses[core::kMaxLinks] = {core::kIdentityPose, core::kIdentityPose, core::kIdentityPose,
                                               core::kIdentityPose, core::kIdentityPose, core::kIdentityPose,
                                               core::kIdentityPose, core::kIdentityPose};
  core::ClearanceReport report{};
  WorkCounter work;
  core::EvaluateClearance(map.value(), model, poses, report, work);
  EXPECT_EQ(work.voxel_reads, core::kMaxLinks);
  ClearanceEvaluator e(map.value(), model, ClearancePath::kCulledMemo);
  WorkCounter culled;
  e.Manipulator(poses, 0, report, culled);
  EXPECT_LE(culled.voxel_reads, 2 * core::kMaxLinks);  // a cluster and its one member per link
}

}  // namespace
