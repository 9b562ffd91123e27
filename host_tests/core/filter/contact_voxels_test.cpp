// Λ and the normal over the contact spheres' voxels (core/filter/
// contact_voxels.hpp) read each distinct voxel once. They must equal the
// plain rule that reads every sphere's voxel, re-implemented here, in value,
// in every read counted and in where the work budget stops them.
#include "core/filter/contact_voxels.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

namespace {

using core::VoxelIndex;

struct RandomMap {
  core::VoxelGridGeometry geometry{8, 8, 8, {0, 0, 0}, 100000, 10000};
  std::vector<std::uint8_t> codes;
  core::VoxelMapView view;

  explicit RandomMap(std::mt19937& rng) : codes(8 * 8 * 8) {
    std::uniform_int_distribution<int> code(0, 30);
    for (auto& c : codes) c = static_cast<std::uint8_t>(code(rng));
    view = core::VoxelMapView::Create(geometry, codes.data(), codes.size()).value();
  }
};

// count voxels drawn from `distinct` of them (border voxels included), so
// that many repeat, in no particular order.
std::vector<VoxelIndex> Contacts(std::mt19937& rng, std::uint32_t count, std::uint32_t distinct) {
  std::uniform_int_distribution<std::uint32_t> axis(0, 7);
  std::vector<VoxelIndex> pool(distinct);
  for (auto& v : pool) v = {axis(rng), axis(rng), axis(rng)};
  std::uniform_int_distribution<std::uint32_t> pick(0, distinct - 1);
  std::vector<VoxelIndex> out(count);
  for (auto& v : out) v = pool[pick(rng)];
  return out;
}

core::Vec3Um RandomCommand(std::mt19937& rng) {
  std::uniform_int_distribution<int> c(-3, 3);
  return {c(rng) * 1000, c(rng) * 1000, c(rng) * 1000};
}

// The plain rules: one SlipperyMask and one CodeGradient per sphere.
core::LambdaMask PlainLambda(const core::VoxelMapView& map, const std::vector<VoxelIndex>& v, const core::Vec3Um& d,
                             core::WorkCounter& work) {
  core::LambdaMask lambda{};
  core::ForNeighbourhoods(work, static_cast<std::uint32_t>(v.size()), core::kMaxReadsPerSlipperyMask,
                          [&](std::uint32_t c) { lambda = core::And(lambda, core::SlipperyMask(map, v[c], d, work)); });
  return lambda;
}

bool PlainNormal(const core::VoxelMapView& map, const std::vector<VoxelIndex>& v, core::DirectionQ14& normal,
                 core::WorkCounter& work) {
  core::GradientSum sum;
  core::ForNeighbourhoods(work, static_cast<std::uint32_t>(v.size()), core::kMaxReadsPerCodeGradient,
                          [&](std::uint32_t c) { sum.Add(core::CodeGradient(map, v[c], work)); });
  return !work.stopped && sum.Direction(normal);
}

void ExpectSameWork(const core::WorkCounter& a, const core::WorkCounter& b) {
  EXPECT_EQ(a.voxel_reads, b.voxel_reads);
  EXPECT_EQ(a.neighbour_reads, b.neighbour_reads);
  EXPECT_EQ(a.stopped, b.stopped);
  EXPECT_EQ(a.Units(), b.Units());
}

TEST(ContactRepeats, EachContactNamesTheEarliestInItsVoxelAndTheFirstsCountTheirCopies) {
  std::mt19937 rng(11);
  auto repeats = std::make_unique<core::ContactRepeats>();
  for (int trial = 0; trial < 200; ++trial) {
    const std::uint32_t count = std::uniform_int_distribution<std::uint32_t>(1, 400)(rng);
    const std::uint32_t distinct = std::uniform_int_distribution<std::uint32_t>(1, 60)(rng);
    const std::vector<VoxelIndex> v = Contacts(rng, count, distinct);
    core::FindContactRepeats(v.data(), count, *repeats);
    std::uint32_t total = 0;
    for (std::uint32_t c = 0; c < count; ++c) {
      std::uint32_t earliest = c;
      for (std::uint32_t e = 0; e < c && earliest == c; ++e) {
        if (v[e].i == v[c].i && v[e].j == v[c].j && v[e].k == v[c].k) earliest = e;
      }
      // The table holds at least twice the contacts: every repeat is found;
      // below the threshold each contact is read itself.
      const std::uint32_t want = count < core::kMinContactsToShare ? c : earliest;
      ASSERT_EQ(repeats->first[c], want) << "trial " << trial << " contact " << c;
      if (want == c) total += repeats->copies[c];
    }
    EXPECT_EQ(total, count);
  }
}

TEST(ContactRepeats, MoreDistinctVoxelsThanSlotsAreEachReadThemselves) {
  std::vector<VoxelIndex> v;
  for (std::uint32_t k = 0; k < 16; ++k) {
    for (std::uint32_t j = 0; j < 16; ++j) {
      for (std::uint32_t i = 0; i < 8; ++i) v.push_back({i, j, k});
    }
  }
  ASSERT_EQ(v.size(), core::kMaxSpheres);
  auto repeats = std::make_unique<core::ContactRepeats>();
  core::FindContactRepeats(v.data(), static_cast<std::uint32_t>(v.size()), *repeats);
  for (std::uint32_t c = 0; c < v.size(); ++c) {
    ASSERT_EQ(repeats->first[c], c);
    ASSERT_EQ(repeats->copies[c], 1u);
  }
}

TEST(ContactRepeats, LambdaAndNormalEqualThePlainRulesInValueReadsAndBudget) {
  std::mt19937 rng(5);
  auto repeats = std::make_unique<core::ContactRepeats>();
  int stopped_lambda = 0, stopped_normal = 0, normals = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const RandomMap map(rng);
    const std::uint32_t count = std::uniform_int_distribution<std::uint32_t>(1, 200)(rng);
    const std::vector<VoxelIndex> v = Contacts(rng, count, std::uniform_int_distribution<std::uint32_t>(1, 40)(rng));
    const core::Vec3Um d = RandomCommand(rng);
    core::FindContactRepeats(v.data(), count, *repeats);
    // Unlimited, then a limit anywhere in the work the plain rule needs.
    core::WorkCounter full;
    PlainLambda(map.view, v, d, full);
    const std::uint64_t limits[2] = {~std::uint64_t{0},
                                     std::uniform_int_distribution<std::uint64_t>(0, full.Units() + 10)(rng)};
    for (const std::uint64_t limit : limits) {
      core::WorkCounter plain, ours;
      plain.work_limit = ours.work_limit = limit;
      const core::LambdaMask want = PlainLambda(map.view, v, d, plain);
      const core::LambdaMask got = core::ContactLambda(map.view, v.data(), *repeats, count, d, ours);
      EXPECT_EQ(got, want) << "trial " << trial;  // partial ones too: a repeat's λ is its first's
      ExpectSameWork(ours, plain);
      stopped_lambda += plain.stopped ? 1 : 0;

      core::WorkCounter plain_n = plain, ours_n = ours;
      plain_n.stopped = ours_n.stopped = false;
      core::DirectionQ14 want_normal{}, got_normal{};
      const bool want_ok = PlainNormal(map.view, v, want_normal, plain_n);
      const bool got_ok = core::ContactNormal(map.view, v.data(), *repeats, count, got_normal, ours_n);
      EXPECT_EQ(got_ok, want_ok) << "trial " << trial;
      if (want_ok && got_ok) {
        EXPECT_EQ(got_normal.x, want_normal.x);
        EXPECT_EQ(got_normal.y, want_normal.y);
        EXPECT_EQ(got_normal.z, want_normal.z);
        ++normals;
      }
      ExpectSameWork(ours_n, plain_n);
      stopped_normal += plain_n.stopped ? 1 : 0;
    }
  }
  // The trials reached every case they are meant to.
  EXPECT_GT(stopped_lambda, 20);
  EXPECT_GT(stopped_normal, 20);
  EXPECT_GT(normals, 100);
}

TEST(ContactRepeats, ACountAboveTheCapacityIsCutThere) {
  std::vector<VoxelIndex> v(core::kMaxSpheres + 5, VoxelIndex{3, 3, 3});
  auto repeats = std::make_unique<core::ContactRepeats>();
  core::FindContactRepeats(v.data(), static_cast<std::uint32_t>(v.size()), *repeats);
  EXPECT_EQ(repeats->copies[0], core::kMaxSpheres);
  std::mt19937 rng(2);
  const RandomMap map(rng);
  core::WorkCounter work;
  core::ContactLambda(map.view, v.data(), *repeats, static_cast<std::uint32_t>(v.size()), {1000, 0, 0}, work);
  EXPECT_EQ(work.voxel_reads, 2 * core::kMaxSpheres);  // V(v_a) and one face per sphere, kMaxSpheres spheres
}

}  // namespace
