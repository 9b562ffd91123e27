// VoxelMapView (core/map/voxel_map.hpp): what Create accepts and refuses,
// where a point lands, neighbour reads at the border, and the half-diagonal
// that every clearance relies on.
#include "core/map/voxel_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace {

using core::Status;
using core::VoxelGridGeometry;
using core::VoxelIndex;
using core::VoxelMapView;

VoxelGridGeometry Geometry(std::uint16_t nx, std::uint16_t ny, std::uint16_t nz, std::int32_t rho = 100000,
                           std::int32_t step = 10000, core::Vec3Um origin = {0, 0, 0}) {
  return {nx, ny, nz, origin, rho, step};
}

Status CreateStatus(const VoxelGridGeometry& g, const std::uint8_t* codes, std::size_t count) {
  return VoxelMapView::Create(g, codes, count).status();
}

TEST(VoxelMap, CreateAcceptsAValidGeometry) {
  std::vector<std::uint8_t> codes(4 * 3 * 2, 7);
  const auto r =
      VoxelMapView::Create(Geometry(4, 3, 2, 150000, 20000, {-1000000, 2000000, -300}), codes.data(), codes.size());
  ASSERT_TRUE(r.ok()) << core::StatusName(r.status());
  EXPECT_EQ(r.value().voxel_count(), 24u);
  EXPECT_EQ(r.value().codes(), codes.data());
  EXPECT_EQ(r.value().geometry().voxel_um, 150000);
  EXPECT_EQ(r.value().geometry().code_step_um, 20000);
  EXPECT_EQ(r.value().geometry().origin_um, (core::Vec3Um{-1000000, 2000000, -300}));
}

TEST(VoxelMap, CreateRejectsZeroDimensions) {
  std::vector<std::uint8_t> codes(16, 1);
  EXPECT_EQ(CreateStatus(Geometry(0, 4, 4), codes.data(), 0), Status::kInvalidArgument);
  EXPECT_EQ(CreateStatus(Geometry(4, 0, 4), codes.data(), 0), Status::kInvalidArgument);
  EXPECT_EQ(CreateStatus(Geometry(4, 4, 0), codes.data(), 0), Status::kInvalidArgument);
  EXPECT_EQ(CreateStatus(Geometry(0, 0, 0), codes.data(), 0), Status::kInvalidArgument);
}

TEST(VoxelMap, CreateRejectsResolutionAndStepOutsideTheirBounds) {
  std::vector<std::uint8_t> codes(8, 1);
  for (const std::int32_t rho : {0, -1, -100000, core::kMinVoxelUm - 1, core::kMaxVoxelUm + 1, INT32_MAX, INT32_MIN}) {
    EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, rho), codes.data(), 8), Status::kInvalidArgument) << rho;
  }
  for (const std::int32_t step : {0, -1, core::kMinCodeStepUm - 1, core::kMaxCodeStepUm + 1, INT32_MIN}) {
    EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, 100000, step), codes.data(), 8), Status::kInvalidArgument) << step;
  }
  // The bounds themselves are accepted.
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, core::kMinVoxelUm), codes.data(), 8), Status::kOk);
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, core::kMaxVoxelUm), codes.data(), 8), Status::kOk);
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, 100000, core::kMinCodeStepUm), codes.data(), 8), Status::kOk);
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, 100000, core::kMaxCodeStepUm), codes.data(), 8), Status::kOk);
}

TEST(VoxelMap, CreateRejectsNullCodes) {
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2), nullptr, 8), Status::kInvalidArgument);
}

TEST(VoxelMap, CreateRejectsASizeMismatch) {
  std::vector<std::uint8_t> codes(64, 1);
  EXPECT_EQ(CreateStatus(Geometry(4, 4, 4), codes.data(), 63), Status::kOutOfRange);
  EXPECT_EQ(CreateStatus(Geometry(4, 4, 4), codes.data(), 65), Status::kOutOfRange);
  EXPECT_EQ(CreateStatus(Geometry(4, 4, 4), codes.data(), 0), Status::kOutOfRange);
  EXPECT_EQ(CreateStatus(Geometry(4, 4, 4), codes.data(), 64), Status::kOk);
  // nx * ny * nz = 2^32: on a 32-bit target a size_t product wraps to 0 (and
  // 2^32 + 2^24 to 2^24). Regression: the check is done in 64 bits.
  EXPECT_EQ(CreateStatus(Geometry(4096, 4096, 256, 1000), codes.data(), 0), Status::kOutOfRange);
  EXPECT_EQ(CreateStatus(Geometry(4096, 4096, 257, 1000), codes.data(), std::size_t{1} << 24), Status::kOutOfRange);
}

TEST(VoxelMap, CreateRejectsAnOutOfRangeExtent) {
  std::vector<std::uint8_t> codes(8, 1);
  constexpr std::int32_t k2000m = 2000 * core::kUmPerM;
  // The far corner origin + n * ρ must stay within ±2000 m on every axis.
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, 1000000, 10000, {k2000m - 2000000, 0, 0}), codes.data(), 8), Status::kOk);
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, 1000000, 10000, {k2000m - 1999999, 0, 0}), codes.data(), 8),
            Status::kOutOfRange);
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, 1000000, 10000, {0, k2000m, 0}), codes.data(), 8), Status::kOutOfRange);
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, 1000000, 10000, {0, 0, -k2000m}), codes.data(), 8), Status::kOk);
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, 1000000, 10000, {0, 0, -k2000m - 1}), codes.data(), 8), Status::kOutOfRange);
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, 1000000, 10000, {INT32_MAX, 0, 0}), codes.data(), 8), Status::kOutOfRange);
  EXPECT_EQ(CreateStatus(Geometry(2, 2, 2, 1000000, 10000, {0, INT32_MIN, 0}), codes.data(), 8), Status::kOutOfRange);
  // A long thin map: 65535 voxels of 10 m is far beyond 2000 m.
  std::vector<std::uint8_t> many(65535, 1);
  EXPECT_EQ(CreateStatus(Geometry(65535, 1, 1, core::kMaxVoxelUm), many.data(), many.size()), Status::kOutOfRange);
}

class LocateTest : public ::testing::TestWithParam<std::int32_t> {};

TEST_P(LocateTest, FacesAndOffsets) {
  const std::int32_t rho = GetParam();
  const core::Vec3Um origin{-1234567, 765432, -5};
  constexpr std::uint16_t kN[3] = {5, 4, 3};
  std::vector<std::uint8_t> codes(5 * 4 * 3);
  for (std::size_t n = 0; n < codes.size(); ++n) codes[n] = static_cast<std::uint8_t>(n + 1);
  const auto r = VoxelMapView::Create(Geometry(kN[0], kN[1], kN[2], rho, 10000, origin), codes.data(), codes.size());
  ASSERT_TRUE(r.ok());
  const VoxelMapView& map = r.value();
  VoxelIndex v{};
  // The min face is inside, the max face is outside (voxels are [i, i+1)).
  ASSERT_TRUE(map.Locate(origin, v));
  EXPECT_EQ(v.i, 0u);
  EXPECT_EQ(v.j, 0u);
  EXPECT_EQ(v.k, 0u);
  const core::Vec3Um last{origin.x + kN[0] * rho - 1, origin.y + kN[1] * rho - 1, origin.z + kN[2] * rho - 1};
  ASSERT_TRUE(map.Locate(last, v));
  EXPECT_EQ(v.i, 4u);
  EXPECT_EQ(v.j, 3u);
  EXPECT_EQ(v.k, 2u);
  const std::int32_t o3[3] = {origin.x, origin.y, origin.z};
  for (int axis = 0; axis < 3; ++axis) {
    core::Vec3Um p = origin;
    std::int32_t* c[3] = {&p.x, &p.y, &p.z};
    *c[axis] = o3[axis] + kN[axis] * rho;  // exactly on the max face
    EXPECT_FALSE(map.Locate(p, v)) << "axis " << axis;
    EXPECT_EQ(map.CodeAtPoint(p), 0) << "axis " << axis;
    *c[axis] -= 1;
    EXPECT_TRUE(map.Locate(p, v)) << "axis " << axis;
    *c[axis] = o3[axis] - 1;  // a negative offset
    EXPECT_FALSE(map.Locate(p, v)) << "axis " << axis;
    EXPECT_EQ(map.CodeAtPoint(p), 0) << "axis " << axis;
    *c[axis] = INT32_MIN;
    EXPECT_FALSE(map.Locate(p, v)) << "axis " << axis;
    *c[axis] = INT32_MAX;
    EXPECT_FALSE(map.Locate(p, v)) << "axis " << axis;
  }
  // Every voxel's own faces: i * ρ is in voxel i, i * ρ - 1 in voxel i - 1.
  for (std::uint32_t i = 1; i < kN[0]; ++i) {
    ASSERT_TRUE(map.Locate({origin.x + static_cast<std::int32_t>(i) * rho, origin.y, origin.z}, v));
    EXPECT_EQ(v.i, i);
    ASSERT_TRUE(map.Locate({origin.x + static_cast<std::int32_t>(i) * rho - 1, origin.y, origin.z}, v));
    EXPECT_EQ(v.i, i - 1);
  }
  // Random points against floor((p - o) / ρ), and x-fastest code order.
  std::mt19937_64 rng(0x31u + static_cast<std::uint64_t>(rho));
  for (int n = 0; n < 20000; ++n) {
    const std::int64_t rel[3] = {static_cast<std::int64_t>(rng() % (7 * static_cast<std::uint64_t>(rho))) - 1 * rho,
                                 static_cast<std::int64_t>(rng() % (6 * static_cast<std::uint64_t>(rho))) - 1 * rho,
                                 static_cast<std::int64_t>(rng() % (5 * static_cast<std::uint64_t>(rho))) - 1 * rho};
    const core::Vec3Um p{static_cast<std::int32_t>(origin.x + rel[0]), static_cast<std::int32_t>(origin.y + rel[1]),
                         static_cast<std::int32_t>(origin.z + rel[2])};
    std::int64_t idx[3];
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      idx[a] = static_cast<std::int64_t>(std::floor(static_cast<double>(rel[a]) / rho));
      if (idx[a] < 0 || idx[a] >= kN[a]) inside = false;
    }
    ASSERT_EQ(map.Locate(p, v), inside);
    if (!inside) {
      ASSERT_EQ(map.CodeAtPoint(p), 0);
      continue;
    }
    ASSERT_EQ(v.i, idx[0]);
    ASSERT_EQ(v.j, idx[1]);
    ASSERT_EQ(v.k, idx[2]);
    ASSERT_EQ(map.CodeAtPoint(p), codes[static_cast<std::size_t>(idx[0] + 5 * (idx[1] + 4 * idx[2]))]);
  }
}

INSTANTIATE_TEST_SUITE_P(EvenAndOddResolution, LocateTest, ::testing::Values(100000, 150001, 1000, 1001, 9999999));

TEST(VoxelMap, ADefaultViewIsEmptyEverythingOutside) {
  // What a refused table image leaves behind. Regression: Locate divided by
  // ρ = 0.
  const VoxelMapView empty;
  VoxelIndex v{};
  EXPECT_FALSE(empty.Locate({0, 0, 0}, v));
  EXPECT_FALSE(empty.Locate({5, 5, 5}, v));
  EXPECT_EQ(empty.CodeAtPoint({1, 2, 3}), 0);
  EXPECT_EQ(empty.CodeAt({0, 0, 0}, 1, 1, 1), 0);
  EXPECT_EQ(empty.voxel_count(), 0u);
}

TEST(VoxelMap, CodeAtNeighboursOutsideReadZero) {
  constexpr std::uint16_t n = 3;
  std::vector<std::uint8_t> codes(n * n * n);
  for (std::size_t i = 0; i < codes.size(); ++i) codes[i] = static_cast<std::uint8_t>(100 + i);
  const auto r = VoxelMapView::Create(Geometry(n, n, n), codes.data(), codes.size());
  ASSERT_TRUE(r.ok());
  const VoxelMapView& map = r.value();
  for (std::uint32_t k = 0; k < n; ++k)
    for (std::uint32_t j = 0; j < n; ++j)
      for (std::uint32_t i = 0; i < n; ++i)
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const std::int64_t ni = std::int64_t{i} + di;
              const std::int64_t nj = std::int64_t{j} + dj;
              const std::int64_t nk = std::int64_t{k} + dk;
              const bool inside = ni >= 0 && nj >= 0 && nk >= 0 && ni < n && nj < n && nk < n;
              const std::uint8_t expected =
                  inside ? codes[static_cast<std::size_t>(ni + n * (nj + n * nk))] : std::uint8_t{0};
              ASSERT_EQ(map.CodeAt({i, j, k}, di, dj, dk), expected) << i << j << k << " " << di << dj << dk;
            }
  EXPECT_EQ(map.CodeAt({0, 0, 0}), 100);
  EXPECT_EQ(map.CodeAt({1, 0, 0}), 101);  // x fastest
  EXPECT_EQ(map.CodeAt({0, 1, 0}), 103);
  EXPECT_EQ(map.CodeAt({0, 0, 1}), 109);
  // An index outside the map (never produced by Locate) still reads 0.
  EXPECT_EQ(map.CodeAt({n, 0, 0}), 0);
  EXPECT_EQ(map.CodeAt({0, 0, 0xFFFFFFFFu}), 0);
}

TEST(VoxelMap, CentreOfIsOriginPlusIRhoPlusHalfRhoFloored) {
  std::vector<std::uint8_t> codes(8, 0);
  for (const std::int32_t rho : {100000, 100001, 1001, 1000}) {
    const core::Vec3Um o{-7, 11, 0};
    const auto r = VoxelMapView::Create(Geometry(2, 2, 2, rho, 10000, o), codes.data(), 8);
    ASSERT_TRUE(r.ok());
    const core::Vec3Um c = r.value().CentreOf({1, 0, 1});
    EXPECT_EQ(c, (core::Vec3Um{o.x + rho + rho / 2, o.y + rho / 2, o.z + rho + rho / 2})) << rho;
    VoxelIndex v{};
    ASSERT_TRUE(r.value().Locate(c, v));  // the centre lies in its own voxel
    EXPECT_EQ(v.i, 1u);
    EXPECT_EQ(v.j, 0u);
    EXPECT_EQ(v.k, 1u);
  }
}

TEST(VoxelMap, HalfDiagonalBoundsEveryPointOfTheVoxel) {
  std::vector<std::uint8_t> codes(1, 0);
  std::vector<std::int32_t> rhos = {1000, 1001, 1002, 1003, 99999, 100000, 150000, 150001, 200000, 9999999, 10000000};
  std::mt19937_64 rng(0x32u);
  for (int n = 0; n < 2000; ++n) rhos.push_back(core::kMinVoxelUm + static_cast<std::int32_t>(rng() % 9999001));
  for (const std::int32_t rho : rhos) {
    const auto r = VoxelMapView::Create(Geometry(1, 1, 1, rho, 10000, {0, 0, 0}), codes.data(), 1);
    ASSERT_TRUE(r.ok());
    const VoxelMapView& map = r.value();
    const double hd = map.half_diagonal_um();
    // Sup over the continuous voxel [0, ρ)^3 of |p - c|, c = floor(ρ/2):
    // per axis max(floor(ρ/2), ρ - floor(ρ/2)) = ceil(ρ/2).
    const double sup = std::sqrt(3.0) * static_cast<double>((rho + 1) / 2);
    ASSERT_GE(hd, sup) << rho;
    ASSERT_LE(hd, sup + 1.0) << rho;  // and it is tight: a ceiling, not a guess
    ASSERT_GE(hd, static_cast<double>(rho) * std::sqrt(3.0) / 2.0) << rho;
    // The integer corners of the voxel, measured from CentreOf.
    const core::Vec3Um c = map.CentreOf({0, 0, 0});
    for (const std::int32_t x : {0, rho - 1})
      for (const std::int32_t y : {0, rho - 1})
        for (const std::int32_t z : {0, rho - 1}) {
          const double dx = x - c.x;
          const double dy = y - c.y;
          const double dz = z - c.z;
          ASSERT_LE(std::sqrt(dx * dx + dy * dy + dz * dz), hd) << rho;
        }
  }
}

}  // namespace

namespace {

// The neighbourhood reader that Λ and the code gradient use: the same code
// as CodeAt for every offset, at interior voxels (the unchecked path) and on
// every face, edge and corner of the map (the checked one).
TEST(VoxelMapNeighbourhood, ReadsExactlyWhatCodeAtReads) {
  const core::VoxelGridGeometry g{5, 4, 3, {-1000000, 2000000, 0}, 100000, 10000};
  std::vector<std::uint8_t> codes(std::size_t{g.nx} * g.ny * g.nz);
  for (std::size_t n = 0; n < codes.size(); ++n) codes[n] = static_cast<std::uint8_t>((n * 37 + 11) % 251);
  const auto view = core::VoxelMapView::Create(g, codes.data(), codes.size());
  ASSERT_TRUE(view.ok());
  int interior = 0;
  for (std::uint32_t k = 0; k < g.nz; ++k)
    for (std::uint32_t j = 0; j < g.ny; ++j)
      for (std::uint32_t i = 0; i < g.nx; ++i) {
        const core::VoxelIndex v{i, j, k};
        const core::VoxelMapView::Neighbourhood around(view.value(), v);
        interior += (i > 0 && j > 0 && k > 0 && i + 1 < g.nx && j + 1 < g.ny && k + 1 < g.nz) ? 1 : 0;
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              ASSERT_EQ(around.At(di, dj, dk), view.value().CodeAt(v, di, dj, dk))
                  << i << " " << j << " " << k << " / " << di << " " << dj << " " << dk;
            }
      }
  EXPECT_EQ(interior, 3 * 2 * 1);  // the unchecked path ran
}

}  // namespace
