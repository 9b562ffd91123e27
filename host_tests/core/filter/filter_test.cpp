// FilterCommand's bounded work (the voxel-read counter against
// MaxVoxelReadsPerFilter) and its answer to models it cannot hold.
#include "core/filter/filter.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>
#include <vector>

#include "host_tests/core/filter/filter_rig.hpp"

namespace {

using core::FilterOutcome;
using core::LinkMode;
using core::Vec3Um;
using filter_test::CodeRef;
using filter_test::HandBuiltMap;
using filter_test::PointM;
using filter_test::Rig;

constexpr std::int32_t kK = 50000;

TEST(FilterWork, TheWorstCaseReachesTheDocumentedBound) {
  // Every sphere of the commanded link collides at X_m + ΔX_I, every
  // neighbour of its voxel is level (all 8 reads, Λ = 1), and the re-check
  // runs: 3 * all spheres + 8 * commanded-link spheres.
  ref::OwnedMap m = HandBuiltMap(filter_test::StandardGrid(), 30);
  CodeRef(m, 23, 23, 23) = 0;
  Rig rig(m);
  std::vector<core::SphereUm> bucket(5, core::SphereUm{{0, 0, 0}, 50000});
  const std::uint32_t moving = rig.AddLink(bucket, LinkMode::kSlippery, PointM(2.05, 2.05, 2.05));
  rig.AddLink({{{0, 0, 0}, 50000}, {{100000, 0, 0}, 50000}, {{0, 100000, 0}, 50000}}, LinkMode::kSticky,
              PointM(1.05, 1.05, 1.05));
  const core::FilterResult r = rig.Filter({300000, 300000, 300000}, kK, moving);
  EXPECT_EQ(r.outcome, FilterOutcome::kRecheckFailed) << core::FilterOutcomeName(r.outcome);
  EXPECT_EQ(r.contact_spheres, 5u);
  EXPECT_EQ(core::MaxVoxelReadsPerFilter(8, 5), 64u);
  EXPECT_EQ(r.voxel_reads, core::MaxVoxelReadsPerFilter(8, 5));
}

TEST(FilterWork, RandomCallsStayWithinTheBound) {
  std::mt19937_64 rng(0x81u);
  constexpr std::uint16_t n = 16;
  std::map<FilterOutcome, int> outcomes;
  double worst_ratio = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Random codes: plateaus of 3 x 3 x 3 voxels with random steps between
    // them, so that equal and lower neighbours are both common.
    ref::OwnedMap m = HandBuiltMap({n, n, n, {0, 0, 0}, 100000, 10000}, 0);
    std::uint8_t coarse[6][6][6];
    for (auto& plane : coarse)
      for (auto& row : plane)
        for (auto& c : row) c = static_cast<std::uint8_t>(20 + rng() % 30);
    for (std::uint32_t k = 0; k < n; ++k)
      for (std::uint32_t j = 0; j < n; ++j)
        for (std::uint32_t i = 0; i < n; ++i) CodeRef(m, i, j, k) = coarse[k / 3][j / 3][i / 3];
    Rig rig(m);
    const std::uint32_t links = 1 + static_cast<std::uint32_t>(rng() % core::kMaxLinks);
    for (std::uint32_t l = 0; l < links; ++l) {
      std::vector<core::SphereUm> spheres(rng() % 24);
      for (auto& s : spheres) {
        s = {{static_cast<std::int32_t>(rng() % 600001) - 300000, static_cast<std::int32_t>(rng() % 600001) - 300000,
              static_cast<std::int32_t>(rng() % 600001) - 300000},
             static_cast<std::int32_t>(1 + rng() % 50000)};
      }
      // Inside the 1.6 m map; commands sometimes carry spheres across its
      // border.
      const Vec3Um origin{static_cast<std::int32_t>(400000 + rng() % 800000),
                          static_cast<std::int32_t>(400000 + rng() % 800000),
                          static_cast<std::int32_t>(400000 + rng() % 800000)};
      rig.AddLink(spheres, (rng() & 1) ? LinkMode::kSlippery : LinkMode::kSticky, origin);
    }
    const core::ManipulatorModel model = rig.Model();
    for (int call = 0; call < 50; ++call) {
      Vec3Um cmd{};
      for (std::int32_t* c : {&cmd.x, &cmd.y, &cmd.z}) {
        *c = (rng() % 4 == 0) ? 0 : static_cast<std::int32_t>(rng() % 600001) - 300000;
      }
      const auto link = static_cast<std::uint32_t>(rng() % links);
      const std::int32_t k = static_cast<std::int32_t>(rng() % 150001);
      const core::FilterResult r = rig.Filter(cmd, k, link);
      const std::uint32_t bound = core::MaxVoxelReadsPerFilter(model.TotalSpheres(), model.links[link].sphere_count);
      ASSERT_LE(r.voxel_reads, bound) << "trial " << trial << " call " << call;
      if (bound > 0) worst_ratio = std::max(worst_ratio, static_cast<double>(r.voxel_reads) / bound);
      ++outcomes[r.outcome];
      // Whatever happens, the passed command never adds motion.
      ASSERT_TRUE(r.command_um.x == 0 || r.command_um.x == cmd.x);
      ASSERT_TRUE(r.command_um.y == 0 || r.command_um.y == cmd.y);
      ASSERT_TRUE(r.command_um.z == 0 || r.command_um.z == cmd.z);
    }
  }
  std::printf("20000 random calls: worst reads / bound = %.3f; outcomes:", worst_ratio);
  for (const auto& [o, count] : outcomes) std::printf(" %s %d", core::FilterOutcomeName(o), count);
  std::printf("\n");
  EXPECT_GT(worst_ratio, 0.8);  // the sample gets near the bound
  EXPECT_GT(outcomes[FilterOutcome::kSlid], 100);
  EXPECT_GT(outcomes[FilterOutcome::kRecheckFailed], 100);
  EXPECT_GT(outcomes[FilterOutcome::kStuck], 100);
}

// A model built by hand around caller-owned arrays.
struct BadModel {
  core::SphereUm one[1] = {{{2050000, 2050000, 2050000}, 50000}};
  std::vector<core::SphereUm> many;
  core::ManipulatorModel model{};
  core::PoseUm poses[core::kMaxLinks] = {};
  core::FilterWorkspace ws{};
  ref::OwnedMap owned = HandBuiltMap(filter_test::StandardGrid(), 200);

  BadModel() {
    for (auto& p : poses) p = core::kIdentityPose;
  }
  core::FilterResult Run(std::uint32_t commanded, std::uint32_t provider_link) {
    const core::VoxelMapView map = owned.View();
    core::TranslateOneLink motion{poses, model.link_count, provider_link};
    core::PoseProvider provider(motion);
    core::ClearanceEvaluator clearance(map, model, core::ClearancePath::kExact);
    return core::FilterCommand(clearance, poses, {1000, 0, 0}, {kK, commanded}, provider, ws);
  }
};

void ExpectRefused(const core::FilterResult& r) {
  EXPECT_EQ(r.outcome, FilterOutcome::kUnreachable);
  EXPECT_EQ(r.command_um, (Vec3Um{0, 0, 0}));
  EXPECT_FALSE(r.rotation_passed);
}

TEST(FilterBadInput, MoreLinksThanTheCapacity) {
  BadModel b;
  for (auto& l : b.model.links) l = {b.one, 1, LinkMode::kSticky};
  b.model.link_count = core::kMaxLinks + 1;
  const core::FilterResult r = b.Run(0, 0);
  ExpectRefused(r);
  EXPECT_EQ(r.voxel_reads, 0u);                                       // refused before any work
  EXPECT_EQ(r.current.manipulator_um, core::kOutsideMapClearanceUm);  // no known clearance
  b.model.link_count = 0xFFFFFFFFu;
  ExpectRefused(b.Run(0, 0));
}

TEST(FilterBadInput, MoreSpheresThanTheCapacity) {
  BadModel b;
  b.many.assign(core::kMaxSpheres + 1, core::SphereUm{{2050000, 2050000, 2050000}, 50000});
  b.model.links[0] = {b.many.data(), core::kMaxSpheres + 1, LinkMode::kSlippery};
  b.model.link_count = 1;
  const core::FilterResult r = b.Run(0, 0);
  ExpectRefused(r);
  EXPECT_EQ(r.voxel_reads, 0u);
  // Split over two links, the total still counts.
  b.model.links[0] = {b.many.data(), core::kMaxSpheres, LinkMode::kSlippery};
  b.model.links[1] = {b.one, 1, LinkMode::kSticky};
  b.model.link_count = 2;
  ExpectRefused(b.Run(0, 0));
  // Exactly at the capacity is fine, and the last contact bit is in range.
  b.model.link_count = 1;
  const core::FilterResult ok = b.Run(0, 0);
  EXPECT_EQ(ok.outcome, FilterOutcome::kFree);
  EXPECT_EQ(ok.voxel_reads, 2 * core::kMaxSpheres);
}

TEST(FilterBadInput, SphereCountsThatWrapAUint32Total) {
  // Regression: 0xFFFFFFFF + 2 wraps ManipulatorModel::TotalSpheres() to 1,
  // which passed the capacity check; the filter then walked 2^32 spheres of
  // a one-sphere array and overran the workspace's contact bits (ASan).
  BadModel b;
  b.model.links[0] = {b.one, 0xFFFFFFFFu, LinkMode::kSlippery};
  b.model.links[1] = {b.one, 2, LinkMode::kSticky};
  b.model.link_count = 2;
  ASSERT_EQ(b.model.TotalSpheres(), 1u);
  const core::FilterResult r = b.Run(0, 0);
  ExpectRefused(r);
  EXPECT_EQ(r.voxel_reads, 0u);
}

TEST(FilterBadInput, CommandedLinkOutOfRange) {
  BadModel b;
  b.model.links[0] = {b.one, 1, LinkMode::kSlippery};
  b.model.link_count = 1;
  ExpectRefused(b.Run(1, 0));
  ExpectRefused(b.Run(0xFFFFFFFFu, 0));
  // A TranslateOneLink naming a link that does not exist cannot realise
  // the command (it used to write past the pose array).
  ExpectRefused(b.Run(0, 1));
  ExpectRefused(b.Run(0, core::kMaxLinks));
  EXPECT_EQ(b.Run(0, 0).outcome, FilterOutcome::kFree);
}

TEST(FilterBadInput, APoseProviderThatFailsOnTheRecheckGivesZero) {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{1, 0, 0}, 3.0e6});
  const ref::OwnedMap owned = ref::BuildMap(scene, filter_test::StandardGrid());
  const core::VoxelMapView map = owned.View();
  const core::SphereUm s[] = {{{0, 0, 0}, 50000}};
  core::ManipulatorModel model{};
  model.links[0] = {s, 1, LinkMode::kSlippery};
  model.link_count = 1;
  const core::PoseUm current[1] = {{core::kIdentityQ30, PointM(2.75, 2.05, 2.05)}};
  int calls = 0;
  auto fails_without_rotation = [&](const Vec3Um& t, core::Attitude attitude, core::PoseUm* out) {
    ++calls;
    out[0] = {current[0].rotation, core::Add(current[0].translation_um, t)};
    return attitude != core::Attitude::kHeld;  // the attitude cannot be held
  };
  core::PoseProvider provider(fails_without_rotation);
  core::FilterWorkspace ws{};
  core::ClearanceEvaluator clearance(map, model, core::ClearancePath::kExact);
  const core::FilterResult r = core::FilterCommand(clearance, current, {100000, 50000, 0}, {kK, 0}, provider, ws);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(r.outcome, FilterOutcome::kUnreachable);
  EXPECT_EQ(r.command_um, (Vec3Um{0, 0, 0}));
  EXPECT_EQ(r.lambda, (core::LambdaMask{false, true, true}));
}

}  // namespace
