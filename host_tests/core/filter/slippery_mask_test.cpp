// The single-sphere rule of method §3.2 (core/filter/slippery_mask.hpp):
// hand-picked neighbourhoods, the read count, and random neighbourhoods
// against the reference implementation of the same rule.
#include "core/filter/slippery_mask.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "host_tests/reference/reference_filter.hpp"

namespace {

using core::LambdaMask;
using core::Vec3Um;

// A 3 x 3 x 3 map; the sphere's voxel is the middle one, (1, 1, 1).
struct Block {
  std::vector<std::uint8_t> codes = std::vector<std::uint8_t>(27, 20);
  core::VoxelGridGeometry geometry{3, 3, 3, {0, 0, 0}, 100000, 10000};

  std::uint8_t& At(int di, int dj, int dk) {
    return codes[static_cast<std::size_t>((1 + di) + 3 * ((1 + dj) + 3 * (1 + dk)))];
  }
  LambdaMask Mask(const Vec3Um& d, std::uint32_t* reads = nullptr) const {
    const auto view = core::VoxelMapView::Create(geometry, codes.data(), codes.size());
    EXPECT_TRUE(view.ok());
    core::WorkCounter work;
    const LambdaMask m = core::SlipperyMask(view.value(), {1, 1, 1}, d, work);
    if (reads != nullptr) *reads = work.voxel_reads;
    return m;
  }
};

TEST(SlipperyMask, FlatNeighbourhoodPassesEverything) {
  Block b;
  std::uint32_t reads = 0;
  EXPECT_EQ(b.Mask({5, -7, 9}, &reads), LambdaMask{});
  EXPECT_EQ(reads, core::kMaxReadsPerSlipperyMask);  // V(v_a), 3 faces, 3 edges, the corner
  // Higher neighbours never remove anything.
  for (int n = 0; n < 27; ++n) b.codes[static_cast<std::size_t>(n)] = 50;
  b.At(0, 0, 0) = 20;
  EXPECT_EQ(b.Mask({5, -7, 9}), LambdaMask{});
}

TEST(SlipperyMask, ReadCountFollowsTheCommandedComponents) {
  Block b;
  std::uint32_t reads = 0;
  b.Mask({0, 0, 0}, &reads);
  EXPECT_EQ(reads, 1u);  // only V(v_a)
  b.Mask({3, 0, 0}, &reads);
  EXPECT_EQ(reads, 2u);  // + one face
  b.Mask({3, -4, 0}, &reads);
  EXPECT_EQ(reads, 4u);  // + two faces + one edge
  b.At(1, 0, 0) = 5;     // the x face is lower: no edge involving x is read
  b.Mask({3, -4, 2}, &reads);
  EXPECT_EQ(reads, 5u);  // V, 3 faces, the (y, z) edge
}

TEST(SlipperyMask, FacesOnlyLookInTheCommandedDirection) {
  Block b;
  b.At(-1, 0, 0) = 5;  // lower behind, on -x
  EXPECT_EQ(b.Mask({10, 0, 0}), LambdaMask{});
  EXPECT_EQ(b.Mask({-10, 0, 0}), (LambdaMask{false, true, true}));
  // Equal is not lower: it keeps the clearance.
  b.At(-1, 0, 0) = 20;
  EXPECT_EQ(b.Mask({-10, 0, 0}), LambdaMask{});
  b.At(-1, 0, 0) = 19;
  EXPECT_EQ(b.Mask({-10, 0, 0}), (LambdaMask{false, true, true}));
}

TEST(SlipperyMask, UncommandedComponentsStayOneAndTakeNoPart) {
  Block b;
  b.At(0, 1, 0) = 5;
  b.At(0, -1, 0) = 5;
  b.At(1, 1, 0) = 5;
  EXPECT_EQ(b.Mask({10, 0, 0}), LambdaMask{});  // y not commanded: its lower faces do not matter
}

TEST(SlipperyMask, EdgeAfterAFaceRemovedAComponentIsNotApplied) {
  Block b;
  b.At(1, 0, 0) = 5;  // x face lower: x goes
  b.At(1, 1, 0) = 5;  // the (x, y) edge is lower too, but x is already gone
  EXPECT_EQ(b.Mask({10, 3, 0}), (LambdaMask{false, true, true}));
}

TEST(SlipperyMask, EdgesApplyInOrderAmongSurvivors) {
  Block b;
  b.At(1, 1, 0) = 5;  // (x, y) edge lower
  b.At(1, 0, 1) = 5;  // (x, z) edge lower
  // |x| largest: (x, y) drops y, then (x, z) drops z.
  EXPECT_EQ(b.Mask({10, 5, 5}), (LambdaMask{true, false, false}));
  // |y| > |x| > |z|: (x, y) drops x; the (x, z) edge no longer applies.
  EXPECT_EQ(b.Mask({6, 10, 5}), (LambdaMask{false, true, true}));
}

// Random neighbourhoods and commands, against ref::RefSlipperyMask, which
// is written from the method's in-place pseudo-code.
TEST(SlipperyMask, MatchesTheReferenceOnRandomNeighbourhoods) {
  std::mt19937_64 rng(0x71u);
  int removed_some = 0;
  for (int n = 0; n < 100000; ++n) {
    Block b;
    // Few distinct values, so that equal (not lower) neighbours are common.
    for (auto& c : b.codes) c = static_cast<std::uint8_t>(10 + 5 * (rng() % 4));
    Vec3Um d{};
    std::int32_t* comp[3] = {&d.x, &d.y, &d.z};
    const std::int32_t base = static_cast<std::int32_t>(1 + rng() % 200000);
    for (auto* c : comp) {
      switch (rng() % 5) {
        case 0: *c = 0; break;
        case 1: *c = base; break;  // ties of magnitude, both signs
        case 2: *c = -base; break;
        default: *c = static_cast<std::int32_t>(rng() % 400001) - 200000;
      }
    }
    std::uint32_t reads = 0;
    const LambdaMask got = b.Mask(d, &reads);
    const ref::RefMap rmap(b.geometry, b.codes);
    const std::int64_t v[3] = {1, 1, 1};
    const ref::RefLambda want = ref::RefSlipperyMask(rmap, v, ref::ToRef(d));
    ASSERT_EQ(got.x, want.x) << n;
    ASSERT_EQ(got.y, want.y) << n;
    ASSERT_EQ(got.z, want.z) << n;
    ASSERT_LE(reads, core::kMaxReadsPerSlipperyMask);
    // Never adds motion: an uncommanded component stays 1 and zero.
    const Vec3Um out = core::ApplyMask(got, d);
    ASSERT_TRUE(d.x != 0 || out.x == 0);
    ASSERT_TRUE(d.y != 0 || out.y == 0);
    ASSERT_TRUE(d.z != 0 || out.z == 0);
    if (!(got == LambdaMask{})) ++removed_some;
  }
  EXPECT_GT(removed_some, 25000);  // the sample exercises the rule, not just "pass"
}

TEST(SlipperyMask, AndAndApplyMask) {
  static_assert(core::And({true, false, true}, {true, true, false}) == LambdaMask{true, false, false});
  static_assert(core::ApplyMask({true, false, true}, {1, 2, 3}) == Vec3Um{1, 0, 3});
  static_assert(core::ApplyMask({}, {1, -2, 3}) == Vec3Um{1, -2, 3});
  SUCCEED();
}

}  // namespace
