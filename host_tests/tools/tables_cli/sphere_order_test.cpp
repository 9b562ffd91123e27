// tools/tables/sphere_order: the image's sphere order makes the core's
// clusters (groups of kClusterSize consecutive spheres) compact, and is a
// permutation that the image writer really uses.
#include "tools/tables/sphere_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/clearance/cluster_bounds.hpp"
#include "host_tests/support/test_tables.hpp"

namespace {

bool Less(const core::SphereUm& a, const core::SphereUm& b) {
  if (a.centre_um.x != b.centre_um.x) return a.centre_um.x < b.centre_um.x;
  if (a.centre_um.y != b.centre_um.y) return a.centre_um.y < b.centre_um.y;
  if (a.centre_um.z != b.centre_um.z) return a.centre_um.z < b.centre_um.z;
  return a.radius_um < b.radius_um;
}

std::vector<core::SphereUm> Cloud(std::mt19937_64& rng, std::size_t n) {
  std::uniform_int_distribution<std::int32_t> c(-3'000'000, 3'000'000), r(10'000, 200'000);
  std::vector<core::SphereUm> s;
  for (std::size_t i = 0; i < n; ++i) s.push_back({{c(rng), c(rng) / 3, c(rng) / 2}, r(rng)});
  return s;
}

// Sum over groups of the largest member distance from the group's mean.
double Spread(const std::vector<core::SphereUm>& s, std::size_t leaf) {
  double total = 0;
  for (std::size_t b = 0; b < s.size(); b += leaf) {
    const std::size_t e = std::min(s.size(), b + leaf);
    double m[3] = {0, 0, 0};
    for (std::size_t i = b; i < e; ++i) {
      m[0] += s[i].centre_um.x, m[1] += s[i].centre_um.y, m[2] += s[i].centre_um.z;
    }
    for (double& v : m) v /= static_cast<double>(e - b);
    double worst = 0;
    for (std::size_t i = b; i < e; ++i) {
      worst = std::max(worst, std::hypot(s[i].centre_um.x - m[0], s[i].centre_um.y - m[1], s[i].centre_um.z - m[2]));
    }
    total += worst;
  }
  return total;
}

TEST(SphereOrder, IsAPermutationWithCompactGroups) {
  std::mt19937_64 rng(0x50u);
  for (const std::size_t n : {0u, 1u, 15u, 16u, 17u, 57u, 160u, 328u, 333u}) {
    const std::vector<core::SphereUm> in = Cloud(rng, n);
    const std::vector<core::SphereUm> out = tools::ClusterOrder(in, core::kClusterSize);
    ASSERT_EQ(out.size(), in.size());
    std::vector<core::SphereUm> a = in, b = out;
    std::sort(a.begin(), a.end(), Less);
    std::sort(b.begin(), b.end(), Less);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(a[i].centre_um, b[i].centre_um);
      ASSERT_EQ(a[i].radius_um, b[i].radius_um);
    }
    if (n <= core::kClusterSize) {
      for (std::size_t i = 0; i < n; ++i)
        EXPECT_EQ(out[i].centre_um, in[i].centre_um) << "a single group keeps its order";
    }
    if (n >= 57) {
      EXPECT_LT(Spread(out, core::kClusterSize), 0.6 * Spread(in, core::kClusterSize)) << n;
    }
  }
  // Deterministic.
  const std::vector<core::SphereUm> in = Cloud(rng, 200);
  const auto o1 = tools::ClusterOrder(in, 16), o2 = tools::ClusterOrder(in, 16);
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_EQ(o1[i].centre_um, o2[i].centre_um);
}

TEST(SphereOrder, TheImageWriterUsesIt) {
  std::mt19937_64 rng(0x51u);
  test_support::MapSpec spec;
  spec.n[0] = spec.n[1] = spec.n[2] = 8;
  tools::ImageContents c = test_support::TestContents(spec, [](double, double, double z) { return z + 1; });
  c.links[2].spheres = Cloud(rng, 100);
  const test_support::TestTables t = test_support::MakeTables(c);
  const std::vector<core::SphereUm> want = tools::ClusterOrder(c.links[2].spheres, core::kClusterSize);
  ASSERT_EQ(t.view.model.links[2].sphere_count, 100u);
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(t.view.model.links[2].spheres[i].centre_um, want[i].centre_um) << i;
    EXPECT_EQ(t.view.model.links[2].spheres[i].radius_um, want[i].radius_um) << i;
  }
}

}  // namespace
