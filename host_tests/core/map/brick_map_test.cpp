// Fine bricks (core/map/brick_grid.hpp, voxel_map.hpp): the clearance of a
// point never exceeds the exact distance to analytic obstacles (a half-space
// and a box, distances computed here independently of the core), at random
// points, on brick borders and across the coarse-to-fine transition; the
// fast path agrees with the plain one bit for bit; bricks tighten the bound
// near the surface; only the bucket link looks them up; WithBricks refuses
// every index out of range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/clearance/clearance.hpp"
#include "core/clearance/evaluator.hpp"
#include "core/kinematics/excavator_params.hpp"
#include "core/map/voxel_map.hpp"

namespace {

using core::BrickGrid;
using core::VoxelGridGeometry;
using core::VoxelMapView;

constexpr std::int32_t kRho = 150000;     // 15 cm
constexpr std::uint32_t kN = 6;           // 2.5 cm fine voxels
constexpr std::int32_t kStep = 16000;     // δ
constexpr std::int32_t kFineStep = 2000;  // δ_f
constexpr std::uint8_t kBandCode = 20;    // bricks where the coarse code <= 20 (32 cm)

// The obstacles: ground z <= 0.43 m and a box [1.0, 1.6] x [0.2, 0.9] x [0, 1.2] m, in µm.
double ExactDistanceUm(double x, double y, double z) {
  const double ground = std::max(0.0, z - 430000.0);
  const double lo[3] = {1000000, 200000, 0}, hi[3] = {1600000, 900000, 1200000};
  const double p[3] = {x, y, z};
  double sq = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max({lo[a] - p[a], 0.0, p[a] - hi[a]});
    sq += d * d;
  }
  return std::min(ground, std::sqrt(sq));
}

std::uint8_t Quantise(double d_um, std::int32_t step) {
  const double c = std::floor((d_um - 1) / step);
  return c <= 0 ? 0 : c >= 255 ? 255 : static_cast<std::uint8_t>(c);
}

struct BrickScene {
  VoxelGridGeometry g{16, 12, 10, {0, 0, 0}, kRho, kStep};
  std::vector<std::uint8_t> codes;
  std::vector<std::uint16_t> directory, tables;
  std::vector<std::uint8_t> fine;
  VoxelMapView coarse, map;
  std::uint32_t bricks = 0;

  BrickScene() {
    codes.resize(std::size_t{g.nx} * g.ny * g.nz);
    const std::uint32_t sx = 4, sy = 3, sz = 3;  // ceil(n / 4)
    directory.assign(sx * sy * sz, core::kNoBrick);
    const std::int32_t rf = kRho / static_cast<std::int32_t>(kN);
    for (std::uint32_t k = 0; k < g.nz; ++k) {
      for (std::uint32_t j = 0; j < g.ny; ++j) {
        for (std::uint32_t i = 0; i < g.nx; ++i) {
          const double cx = i * kRho + kRho / 2, cy = j * kRho + kRho / 2, cz = k * kRho + kRho / 2;
          const std::uint8_t code = Quantise(ExactDistanceUm(cx, cy, cz), kStep);
          codes[(k * g.ny + j) * g.nx + i] = code;
          // Every third voxel in the band is left without a brick: the
          // coarse-to-fine transition happens inside the band too.
          if (code > kBandCode || (i + j + k) % 3 == 0) continue;
          std::uint16_t& t = directory[((k / 4) * sy + j / 4) * sx + i / 4];
          if (t == core::kNoBrick) {
            t = static_cast<std::uint16_t>(tables.size() / 64);
            tables.resize(tables.size() + 64, core::kNoBrick);
          }
          tables[t * 64u + ((k % 4) * 16 + (j % 4) * 4 + i % 4)] = static_cast<std::uint16_t>(bricks++);
          for (std::uint32_t fk = 0; fk < kN; ++fk) {
            for (std::uint32_t fj = 0; fj < kN; ++fj) {
              for (std::uint32_t fi = 0; fi < kN; ++fi) {
                const double fx = i * kRho + fi * rf + rf / 2, fy = j * kRho + fj * rf + rf / 2,
                             fz = k * kRho + fk * rf + rf / 2;
                fine.push_back(Quantise(ExactDistanceUm(fx, fy, fz), kFineStep));
              }
            }
          }
        }
      }
    }
    coarse = VoxelMapView::Create(g, codes.data(), codes.size()).value();
    const auto with = coarse.WithBricks(Grid());
    EXPECT_TRUE(with.ok()) << core::StatusName(with.status());
    map = with.value();
  }

  BrickGrid Grid() const {
    BrickGrid b;
    b.subdivision = kN;
    b.fine_voxel_um = kRho / static_cast<std::int32_t>(kN);
    b.fine_code_step_um = kFineStep;
    b.band_max_code = kBandCode;
    b.brick_count = bricks;
    b.table_count = static_cast<std::uint32_t>(tables.size() / 64);
    // The directory over the whole superblock grid: a box that covers it.
    b.box_count[0] = 4;
    b.box_count[1] = 3;
    b.box_count[2] = 3;
    b.directory_count = static_cast<std::uint32_t>(directory.size());
    b.directory = directory.data();
    b.tables = tables.data();
    b.codes = fine.data();
    return b;
  }
};

std::int32_t PointUm(const VoxelMapView& map, const core::Vec3Um& p) {
  core::WorkCounter work;
  return core::PointClearanceUm(map, p, work);
}

// Conservative and never worse than the coarse map alone, at p.
void ExpectSafeAt(const BrickScene& s, const core::Vec3Um& p) {
  const std::int32_t with = PointUm(s.map, p);
  const std::int32_t without = PointUm(s.coarse, p);
  ASSERT_LE(with, ExactDistanceUm(p.x, p.y, p.z) + 1e-6) << p.x << "," << p.y << "," << p.z;
  ASSERT_GE(with, without) << p.x << "," << p.y << "," << p.z;
}

TEST(BrickMap, RandomPointsNeverExceedTheExactDistance) {
  const BrickScene s;
  ASSERT_GT(s.bricks, 100u);
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::int32_t> x(0, 16 * kRho - 1), y(0, 12 * kRho - 1), z(0, 10 * kRho - 1);
  for (int n = 0; n < 200000; ++n) ExpectSafeAt(s, {x(rng), y(rng), z(rng)});
}

TEST(BrickMap, BrickBordersNeverExceedTheExactDistance) {
  const BrickScene s;
  const std::int32_t rf = kRho / static_cast<std::int32_t>(kN);
  // Every fine border (both sides) on a plane of points through the band.
  const std::int32_t offsets[] = {0, 1, rf / 2, rf - 1, rf, kRho - rf, kRho - 1};
  for (std::int32_t i = 0; i < 16; ++i) {
    for (std::int32_t k = 1; k < 6; ++k) {
      for (const std::int32_t ox : offsets) {
        for (const std::int32_t oz : offsets) {
          for (const std::int32_t y : {kRho + 1, 5 * kRho - 1, 5 * kRho, 7 * kRho + rf}) {
            ExpectSafeAt(s, {i * kRho + ox, y, k * kRho + oz});
          }
        }
      }
    }
  }
}

TEST(BrickMap, TheCoarseToFineTransitionKeepsTheCoarseValueOutsideABrick) {
  const BrickScene s;
  std::uint32_t without_brick = 0, with_brick = 0, tighter = 0;
  for (std::uint32_t k = 0; k < s.g.nz; ++k) {
    for (std::uint32_t j = 0; j < s.g.ny; ++j) {
      for (std::uint32_t i = 0; i < s.g.nx; ++i) {
        // A point one µm inside this voxel, across the face from its neighbour.
        const core::Vec3Um p{static_cast<std::int32_t>(i) * kRho, static_cast<std::int32_t>(j) * kRho + 7,
                             static_cast<std::int32_t>(k) * kRho + kRho - 1};
        ExpectSafeAt(s, p);
        if (s.map.BrickOf(i, j, k) == core::kNoBrick) {
          ++without_brick;
          ASSERT_EQ(PointUm(s.map, p), PointUm(s.coarse, p)) << i << "," << j << "," << k;
        } else {
          ++with_brick;
          tighter += PointUm(s.map, p) > PointUm(s.coarse, p) ? 1u : 0u;
        }
      }
    }
  }
  EXPECT_GT(without_brick, 0u);
  EXPECT_GT(with_brick, 0u);
  EXPECT_GT(tighter, with_brick / 2) << "bricks should tighten most points they cover";
}

TEST(BrickMap, BricksTightenTheBoundNearTheSurface) {
  const BrickScene s;
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::int32_t> x(0, 16 * kRho - 1), y(0, 12 * kRho - 1), z(430000, 700000);
  double gap_coarse = 0, gap_fine = 0;
  int n = 0;
  for (int t = 0; t < 20000; ++t) {
    const core::Vec3Um p{x(rng), y(rng), z(rng)};
    core::VoxelIndex v{};
    ASSERT_TRUE(s.map.Locate(p, v));
    if (s.map.BrickOf(v.i, v.j, v.k) == core::kNoBrick) continue;
    const double exact = ExactDistanceUm(p.x, p.y, p.z);
    gap_coarse += exact - PointUm(s.coarse, p);
    gap_fine += exact - PointUm(s.map, p);
    ++n;
  }
  ASSERT_GT(n, 1000);
  // Coarse: up to ρ√3 + δ (about 27.6 cm); fine: up to ρ_f√3 + δ_f (4.5 cm).
  EXPECT_LT(gap_fine / n, 45000.0);
  EXPECT_GT(gap_coarse / n, 2 * gap_fine / n);
}

TEST(BrickMap, TheFastPathAgreesWithThePlainOneBitForBit) {
  const BrickScene s;
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::int32_t> x(-100000, 16 * kRho + 100000), y(0, 12 * kRho - 1), z(0, 10 * kRho - 1),
      r(1000, 200000);
  std::vector<core::SphereUm> spheres(512);
  for (auto& sp : spheres) sp = {{x(rng), y(rng), z(rng)}, r(rng)};
  const core::LinkModel link{spheres.data(), static_cast<std::uint32_t>(spheres.size()), core::LinkMode::kSlippery};
  const core::PoseUm identity = core::kIdentityPose;
  core::WorkCounter fast_work;
  const std::int32_t fast = core::EvaluateLinkClearance(s.map, link, identity, fast_work);
  std::int32_t plain = INT32_MAX;
  core::WorkCounter plain_work;
  for (const auto& sp : spheres) {
    const std::int32_t c = core::SphereClearanceUm(s.map, sp.centre_um, sp.radius_um, plain_work);
    plain = std::min(plain, c);
    const double exact = ExactDistanceUm(sp.centre_um.x, sp.centre_um.y, sp.centre_um.z) - sp.radius_um;
    if (c != core::kOutsideMapClearanceUm) {
      ASSERT_LE(c, exact + 1e-6);
    }
  }
  EXPECT_EQ(fast, plain);
  EXPECT_EQ(fast_work.voxel_reads, plain_work.voxel_reads);
  EXPECT_EQ(fast_work.brick_reads, plain_work.brick_reads);
  EXPECT_GT(fast_work.brick_reads, 0u);
  EXPECT_LE(fast_work.brick_reads, fast_work.voxel_reads);
}

// Only the bucket reads the bricks (ClearanceEvaluator::LinkMap): the same
// spheres give the fine value on the bucket, looking bricks up, and the
// coarse one on every other link, without a brick lookup, on every path.
TEST(BrickMap, OnlyTheBucketLinkLooksUpBricks) {
  const BrickScene s;
  std::mt19937 rng(9);
  // Near the ground (z <= 0.43 m) and the box, inside the band.
  std::uniform_int_distribution<std::int32_t> x(0, 16 * kRho - 1), y(0, 12 * kRho - 1), z(450000, 700000),
      r(10000, 40000);
  std::vector<core::SphereUm> spheres(64);
  for (auto& sp : spheres) sp = {{x(rng), y(rng), z(rng)}, r(rng)};
  core::ManipulatorModel model{};
  model.link_count = core::kExcavatorLinkCount;
  for (std::uint32_t l = 0; l < model.link_count; ++l) {
    model.links[l] = {spheres.data(), static_cast<std::uint32_t>(spheres.size()),
                      l == core::kLinkBucket ? core::LinkMode::kSlippery : core::LinkMode::kSticky};
  }
  core::WorkCounter w_fine, w_coarse;
  const std::int32_t fine = core::EvaluateLinkClearance(s.map, model.links[0], core::kIdentityPose, w_fine);
  const std::int32_t coarse = core::EvaluateLinkClearance(s.coarse, model.links[0], core::kIdentityPose, w_coarse);
  ASSERT_GT(w_fine.brick_reads, 0u);
  ASSERT_GT(fine, coarse) << "the spheres should lie where the bricks tighten the bound";
  EXPECT_EQ(core::EvaluateLinkClearance(s.map.CoarseOnly(), model.links[0], core::kIdentityPose, w_coarse), coarse);
  for (const auto path :
       {core::ClearancePath::kExact, core::ClearancePath::kCulled, core::ClearancePath::kCulledMemo}) {
    core::ClearanceEvaluator evaluator(s.map, model, path);
    for (std::uint32_t l = 0; l < model.link_count; ++l) {
      core::WorkCounter work;
      // Below every value: the culled paths give the exact minimum.
      const std::int32_t got = evaluator.Link(l, core::kIdentityPose, 2000000, work);
      EXPECT_EQ(got, l == core::kLinkBucket ? fine : coarse) << "link " << l;
      EXPECT_EQ(work.brick_reads > 0, l == core::kLinkBucket) << "link " << l;
      // A brick lookup is charged on top of its read.
      EXPECT_EQ(work.Units(), std::uint64_t{work.voxel_reads} * core::kWorkPerSphereRead +
                                  std::uint64_t{work.brick_reads} * core::kWorkPerBrickRead)
          << "link " << l;
    }
  }
  // A budget of every read at the coarse charge: the sticky link's pass
  // fits, the bucket's stops, since each of its reads may look a brick up.
  core::ClearanceEvaluator culled(s.map, model, core::ClearancePath::kCulled);
  core::WorkCounter probe;
  (void)culled.Link(0, core::kIdentityPose, 2000000, probe);
  for (const std::uint32_t l : {std::uint32_t{0}, std::uint32_t{core::kLinkBucket}}) {
    core::WorkCounter work;
    work.work_limit = std::uint64_t{probe.voxel_reads} * core::kWorkPerSphereRead;
    (void)culled.Link(l, core::kIdentityPose, 2000000, work);
    EXPECT_EQ(work.stopped, l == core::kLinkBucket) << "link " << l;
  }
}

// The image stores the directory only over the box of superblocks that name
// a table: inside the box every voxel names the brick the whole directory
// gives it, and outside no voxel has one.
TEST(BrickMap, TheDirectoryBoxKeepsEveryBrickInsideItAndNoneOutside) {
  BrickScene s;
  const std::uint32_t first[3] = {1, 0, 1}, count[3] = {2, 3, 2};  // of 4 x 3 x 3 superblocks
  std::vector<std::uint16_t> boxed;
  for (std::uint32_t z = first[2]; z < first[2] + count[2]; ++z) {
    for (std::uint32_t y = first[1]; y < first[1] + count[1]; ++y) {
      for (std::uint32_t x = first[0]; x < first[0] + count[0]; ++x) boxed.push_back(s.directory[(z * 3 + y) * 4 + x]);
    }
  }
  BrickGrid b = s.Grid();
  for (int a = 0; a < 3; ++a) {
    b.box_first[a] = first[a];
    b.box_count[a] = count[a];
  }
  b.directory = boxed.data();
  b.directory_count = static_cast<std::uint32_t>(boxed.size());
  const auto cropped = s.coarse.WithBricks(b);
  ASSERT_TRUE(cropped.ok()) << core::StatusName(cropped.status());
  std::uint32_t inside_with_brick = 0, outside_with_brick = 0;
  for (std::uint32_t k = 0; k < s.g.nz; ++k) {
    for (std::uint32_t j = 0; j < s.g.ny; ++j) {
      for (std::uint32_t i = 0; i < s.g.nx; ++i) {
        const std::uint32_t v[3] = {i / 4, j / 4, k / 4};
        bool inside = true;
        for (int a = 0; a < 3; ++a) inside = inside && v[a] >= first[a] && v[a] < first[a] + count[a];
        const std::uint16_t whole = s.map.BrickOf(i, j, k);
        EXPECT_EQ(cropped.value().BrickOf(i, j, k), inside ? whole : core::kNoBrick) << i << " " << j << " " << k;
        (inside ? inside_with_brick : outside_with_brick) += whole != core::kNoBrick;
      }
    }
  }
  EXPECT_GT(inside_with_brick, 0u);
  EXPECT_GT(outside_with_brick, 0u);  // the crop removed bricks: the test sees both sides
}

TEST(BrickMap, WithBricksRefusesIndicesAndGeometryOutOfRange) {
  BrickScene s;
  BrickGrid ok = s.Grid();
  ASSERT_TRUE(s.coarse.WithBricks(ok).ok());
  BrickGrid b = ok;
  b.subdivision = 7;  // does not divide ρ with ρ_f = ρ / 6
  EXPECT_FALSE(s.coarse.WithBricks(b).ok());
  b = ok;
  b.subdivision = 1;
  b.fine_voxel_um = kRho;
  EXPECT_FALSE(s.coarse.WithBricks(b).ok());
  b = ok;
  b.fine_code_step_um = 0;
  EXPECT_FALSE(s.coarse.WithBricks(b).ok());
  b = ok;
  b.directory_count -= 1;
  EXPECT_FALSE(s.coarse.WithBricks(b).ok());
  // The directory's box beyond the superblock grid, or empty on an axis.
  b = ok;
  b.box_first[0] = 1;  // x superblocks 1..4 of 0..3
  EXPECT_EQ(s.coarse.WithBricks(b).status(), core::Status::kOutOfRange);
  b = ok;
  b.box_first[2] = 0xFFFFFFFFu;  // first + count wraps in 32 bits
  EXPECT_EQ(s.coarse.WithBricks(b).status(), core::Status::kOutOfRange);
  b = ok;
  b.box_count[1] = 0;
  b.directory_count = 0;
  EXPECT_EQ(s.coarse.WithBricks(b).status(), core::Status::kOutOfRange);
  b = ok;
  b.brick_count = core::kMaxBricks + 1;
  EXPECT_FALSE(s.coarse.WithBricks(b).ok());
  // A directory entry naming a table past the count.
  std::vector<std::uint16_t> dir = s.directory;
  dir[0] = static_cast<std::uint16_t>(ok.table_count);
  b = ok;
  b.directory = dir.data();
  EXPECT_EQ(s.coarse.WithBricks(b).status(), core::Status::kOutOfRange);
  // A table entry naming a brick past the count.
  std::vector<std::uint16_t> tables = s.tables;
  tables.back() = static_cast<std::uint16_t>(ok.brick_count);
  b = ok;
  b.tables = tables.data();
  EXPECT_EQ(s.coarse.WithBricks(b).status(), core::Status::kOutOfRange);
  // No bricks: the coarse map alone, reading nothing else.
  const auto none = s.coarse.WithBricks(BrickGrid{});
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none.value().has_bricks());
  core::WorkCounter work;
  (void)core::PointClearanceUm(none.value(), {10, 10, 10}, work);
  EXPECT_EQ(work.brick_reads, 0u);
}

}  // namespace
