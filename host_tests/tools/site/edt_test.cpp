// The EDT against brute force: exact squared distances between voxel
// centres, on random small grids of every shape, density and cap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "tools/site/edt.hpp"

namespace {

using tools::site::edt::LowerEnvelope;
using tools::site::edt::Scratch;
using tools::site::edt::SquaredEdt;

TEST(LowerEnvelope, MatchesBruteForceOnRandomFunctions) {
  std::mt19937 rng(7);
  Scratch s;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t n = 1 + rng() % 40;
    const std::uint32_t cap = 1 + static_cast<std::uint32_t>(rng() % 2000);
    std::vector<std::uint32_t> f(n), d(n);
    for (auto& v : f) v = (rng() % 4 == 0) ? cap : static_cast<std::uint32_t>(rng() % (cap + 1));
    LowerEnvelope(f.data(), n, cap, d.data(), s);
    for (std::size_t q = 0; q < n; ++q) {
      std::int64_t best = cap;
      for (std::size_t p = 0; p < n; ++p) {
        const std::int64_t dq = static_cast<std::int64_t>(q) - static_cast<std::int64_t>(p);
        best = std::min<std::int64_t>(best, dq * dq + f[p]);
      }
      ASSERT_EQ(d[q], best) << "trial " << trial << " n " << n << " q " << q;
    }
  }
}

TEST(LowerEnvelope, TiesAndEqualParabolas) {
  // Equal values everywhere and symmetric pairs exercise the exact
  // breakpoint comparison (s == z[k]).
  Scratch s;
  const std::vector<std::uint32_t> f = {5, 5, 5, 0, 9, 0, 5, 5};
  std::vector<std::uint32_t> d(f.size());
  LowerEnvelope(f.data(), f.size(), 100, d.data(), s);
  const std::vector<std::uint32_t> expected = {5, 4, 1, 0, 1, 0, 1, 4};
  EXPECT_EQ(d, expected);
}

std::vector<std::uint32_t> BruteForce(const std::vector<std::uint8_t>& occ, int nx, int ny, int nz, std::uint32_t cap) {
  std::vector<std::uint32_t> out(occ.size(), cap);
  const auto at = [nx, ny](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(i);
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::int64_t best = cap;
        for (int c = 0; c < nz; ++c)
          for (int b = 0; b < ny; ++b)
            for (int a = 0; a < nx; ++a) {
              if (!occ[at(a, b, c)]) continue;
              const std::int64_t d =
                  std::int64_t{i - a} * (i - a) + std::int64_t{j - b} * (j - b) + std::int64_t{k - c} * (k - c);
              best = std::min(best, d);
            }
        out[at(i, j, k)] = static_cast<std::uint32_t>(best);
      }
  return out;
}

TEST(SquaredEdt, EqualsBruteForceOnRandomGrids) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 120; ++trial) {
    const int nx = 1 + static_cast<int>(rng() % 13), ny = 1 + static_cast<int>(rng() % 11),
              nz = 1 + static_cast<int>(rng() % 9);
    const double density = std::vector<double>{0.0, 0.002, 0.02, 0.1, 0.5, 0.95}[static_cast<std::size_t>(trial % 6)];
    const std::uint32_t cap = trial % 3 == 0 ? 1000000u : 1 + static_cast<std::uint32_t>(rng() % 60);
    std::vector<std::uint8_t> occ(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) *
                                  static_cast<std::size_t>(nz));
    std::bernoulli_distribution bit(density);
    for (auto& o : occ) o = bit(rng) ? 1 : 0;
    std::vector<std::uint32_t> got(occ.size());
    SquaredEdt(occ.data(), static_cast<std::size_t>(nx), static_cast<std::size_t>(ny), static_cast<std::size_t>(nz),
               cap, got.data(), static_cast<unsigned>(1 + trial % 3));
    const auto want = BruteForce(occ, nx, ny, nz, cap);
    ASSERT_EQ(got, want) << "trial " << trial << " grid " << nx << "x" << ny << "x" << nz << " cap " << cap;
  }
}

TEST(SquaredEdt, SinglePointGivesExactEuclideanDistances) {
  const int n = 31, c = 15;
  std::vector<std::uint8_t> occ(n * n * n, 0);
  const auto un = static_cast<std::size_t>(n);
  auto at = [=](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * un + static_cast<std::size_t>(j)) * un + static_cast<std::size_t>(i);
  };
  occ[at(c, c, c)] = 1;
  std::vector<std::uint32_t> got(occ.size());
  SquaredEdt(occ.data(), n, n, n, 1u << 30, got.data(), 2);
  // (3, 4, 12) away: 9 + 16 + 144 = 13^2 exactly; chamfer or city-block
  // transforms would overestimate it.
  EXPECT_EQ(got[at(c + 3, c + 4, c + 12)], 169u);
  EXPECT_EQ(got[at(c - 3, c + 4, c)], 25u);
  EXPECT_EQ(got[at(0, 0, 0)], 3u * 15 * 15);
  EXPECT_EQ(got[at(c, c, c)], 0u);
}

}  // namespace
