// The fixed-point filter against the double-precision reference of method
// §2–3 (host_tests/reference/reference_filter.hpp), on random scenes,
// models, poses, commands and k.
//
// The documented band. The two implementations take the same decisions
// except where a decision of the reference is within kBandUm of flipping:
//   - a clearance within kBandUm of k: the reference subtracts the
//     method's exact ρ√3/2, the core its integer bound ceil(√3 ceil(ρ/2))
//     (its centres sit at floor(ρ/2)), up to √3/2 + 1 = 1.87 µm more for odd
//     ρ. (Comparisons of two clearances, the back-out rule, need no band:
//     both sides carry the same constant, so their difference is the same
//     integer in both implementations.)
//   - a sphere centre within kBandUm of a voxel face: the core rounds each
//     rotated centre to the µm (<= 0.5 µm plus the Q30 matrix rounding), so
//     it may land in the neighbouring voxel.
// Outside the band the agreement must be 100 %: same outcome, same Λ, same
// filtered command bit for bit, same contact count, and clearances within
// kBandUm. With exact (unquantised) distances in the reference, the core's
// codes are up to δ lower, so there the band is δ + kBandUm around k and
// only the sticky decision "f_r(X_m + ΔX_I) >= k" is compared, for machines
// clear of k at X_m (back-out compares two estimates whose quantisation
// residuals differ, which no band around k decides; the slippery rule
// compares codes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <vector>

#include "core/filter/filter.hpp"
#include "host_tests/reference/reference_filter.hpp"

namespace {

using core::FilterOutcome;
using core::LinkMode;
using core::Vec3Um;

constexpr double kBandUm = 2.0;
constexpr int kTrials = 20000;

ref::Scene MakeScene() {
  ref::Scene s;
  s.Add(ref::HalfSpace{{0, 0, -1}, -0.6e6});  // floor z <= 0.6 m
  s.Add(ref::HalfSpace{{1, 0, 0}, 4.2e6});    // wall x >= 4.2 m
  const ref::Vec3 tilted = ref::Normalised({-0.3, 1.0, 0.45});
  s.Add(ref::HalfSpace{tilted, ref::Dot(tilted, {2.5e6, 4.4e6, 1.0e6})});  // a sloped bank
  s.Add(ref::Box{{1.5e6, 3.0e6, 0.0}, {2.1e6, 3.8e6, 1.6e6}});
  s.Add(ref::Ball{{2.8e6, 1.2e6, 2.2e6}, 0.5e6});
  return s;
}

core::VoxelGridGeometry Grid(std::int32_t rho, std::int32_t step) {
  const auto n = [rho](double metres) { return static_cast<std::uint16_t>(std::ceil(metres * 1e6 / rho)); };
  return {n(5.0), n(5.0), n(4.0), {0, 0, 0}, rho, step};
}

struct Trial {
  std::vector<std::vector<core::SphereUm>> spheres;  // [link]
  core::ManipulatorModel model{};
  std::vector<core::PoseUm> poses;
  Vec3Um command{};
  std::int32_t k_um = 0;
  std::uint32_t link = 1;
};

std::int32_t Uniform(std::mt19937_64& rng, std::int32_t lo, std::int32_t hi) {
  return lo + static_cast<std::int32_t>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
}

Trial MakeTrial(std::mt19937_64& rng, bool rotate) {
  Trial t;
  // Link 0, sticky: a "stick" of four spheres. Link 1, slippery: a "bucket".
  t.spheres.resize(2);
  for (int s = 0; s < 4; ++s) t.spheres[0].push_back({{-250000 * s, 0, 0}, 100000});
  const int bucket_spheres = 1 + static_cast<int>(rng() % 6);
  for (int s = 0; s < bucket_spheres; ++s) {
    t.spheres[1].push_back(
        {{Uniform(rng, -250000, 250000), Uniform(rng, -250000, 250000), Uniform(rng, -250000, 250000)},
         Uniform(rng, 50000, 200000)});
  }
  t.model.links[0] = {t.spheres[0].data(), 4, LinkMode::kSticky};
  t.model.links[1] = {t.spheres[1].data(), static_cast<std::uint32_t>(bucket_spheres), LinkMode::kSlippery};
  t.model.link_count = 2;
  auto rotation = [&]() {
    if (!rotate) return core::kIdentityQ30;
    const core::Mat3Q30 yaw = core::RotationZ(core::SinCos({static_cast<std::int32_t>(rng())}));
    return core::Multiply(yaw, core::RotationPitchUp(core::SinCos({static_cast<std::int32_t>(rng()) >> 3})));
  };
  const Vec3Um bucket{Uniform(rng, 400000, 4600000), Uniform(rng, 400000, 4600000), Uniform(rng, 700000, 2400000)};
  const Vec3Um stick =
      core::Add(bucket, {Uniform(rng, -300000, 300000), Uniform(rng, -300000, 300000), Uniform(rng, 500000, 900000)});
  // kMaxLinks entries, the unused ones identity: no compiler then sees a
  // pose array shorter than the core's loop bound (-Warray-bounds at -O2).
  t.poses.assign(core::kMaxLinks, core::kIdentityPose);
  t.poses[0] = {rotation(), stick};
  t.poses[1] = {rotation(), bucket};
  // Commands: some components zero, some ties of magnitude.
  const std::int32_t base = Uniform(rng, 1, 350000);
  for (std::int32_t* c : {&t.command.x, &t.command.y, &t.command.z}) {
    switch (rng() % 6) {
      case 0: *c = 0; break;
      case 1: *c = base; break;
      case 2: *c = -base; break;
      default: *c = Uniform(rng, -350000, 350000);
    }
  }
  t.k_um = Uniform(rng, 0, 150000);
  t.link = (rng() % 5 == 0) ? 0 : 1;
  return t;
}

// Exact distance of every sphere at the poses, for the safety check.
double TrueClearance(const ref::Scene& scene, const Trial& t, const std::vector<core::PoseUm>& poses) {
  double f = ref::kInf;
  for (std::size_t l = 0; l < t.spheres.size(); ++l)
    for (const core::SphereUm& s : t.spheres[l]) {
      f = std::min(f, scene.DistanceUm(ref::ToRef(core::Apply(poses[l], s.centre_um))) - s.radius_um);
    }
  return f;
}

double FixedAsRef(std::int32_t v) { return v == core::kOutsideMapClearanceUm ? -ref::kInf : v; }

TEST(ReferenceComparison, SameDecisionsOutsideTheBand) {
  const ref::Scene scene = MakeScene();
  std::mt19937_64 rng(0x91u);
  std::map<FilterOutcome, int> outcomes;
  int compared = 0, in_band = 0, agree = 0, unsafe = 0;
  for (const auto& [rho, step] : {std::pair{150000, 20000}, std::pair{100001, 10000}}) {
    const core::VoxelGridGeometry g = Grid(rho, step);
    const ref::OwnedMap owned = ref::BuildMap(scene, g);
    const core::VoxelMapView map = owned.View();
    const ref::RefMap rmap(scene, g, /*quantised=*/true);
    for (int n = 0; n < kTrials / 2; ++n) {
      const Trial t = MakeTrial(rng, /*rotate=*/n % 2 == 1);
      core::TranslateOneLink motion{t.poses.data(), 2, t.link};
      core::PoseProvider provider(motion);
      core::FilterWorkspace ws{};
      core::ClearanceEvaluator clearance(map, t.model, core::ClearancePath::kExact);
      const core::FilterResult got =
          core::FilterCommand(clearance, t.poses.data(), t.command, {t.k_um, t.link}, provider, ws);

      std::vector<ref::RefPose> rposes;
      for (std::size_t l = 0; l < t.spheres.size(); ++l) rposes.push_back(ref::FromCore(t.poses[l]));
      const ref::RefModel rmodel = ref::FromCore(t.model);
      const ref::RefFilterResult want = ref::RefFilterCommand(rmap, rmodel, rposes, ref::ToRef(t.command), t.k_um,
                                                              t.link, ref::TranslateOneLinkRef(rposes, t.link));
      ++outcomes[got.outcome];
      ASSERT_LE(got.voxel_reads,
                core::MaxVoxelReadsPerFilter(t.model.TotalSpheres(), t.model.links[t.link].sphere_count));

      // Safety, whatever the band: a motion the core accepts as clear of k
      // is clear of k in truth (exact distances at the core's centres).
      if (got.command_um != Vec3Um{0, 0, 0} && got.accepted.manipulator_um >= t.k_um) {
        std::vector<core::PoseUm> after(core::kMaxLinks);
        motion(got.command_um, got.outcome == FilterOutcome::kFree ? core::Attitude::kCommanded : core::Attitude::kHeld,
               after.data());
        if (TrueClearance(scene, t, after) < t.k_um) ++unsafe;
      }

      ++compared;
      if (want.margins.k_gap_um < kBandUm || want.margins.face_gap_um < kBandUm) {
        ++in_band;
        continue;
      }
      const bool same_outcome = got.outcome == want.outcome;
      const bool same_command = got.command_um.x == want.command_um.x && got.command_um.y == want.command_um.y &&
                                got.command_um.z == want.command_um.z;
      const bool same_lambda =
          got.lambda.x == want.lambda.x && got.lambda.y == want.lambda.y && got.lambda.z == want.lambda.z;
      const bool same_contacts =
          got.contact_spheres == want.contact_spheres || got.outcome == FilterOutcome::kUnreachable;
      const double cur = FixedAsRef(got.current.manipulator_um);
      const double acc = FixedAsRef(got.accepted.manipulator_um);
      const bool close_current =
          (std::isinf(cur) && cur == want.current_um) || std::fabs(cur - want.current_um) <= kBandUm;
      const bool close_accepted =
          (std::isinf(acc) && acc == want.accepted_um) || std::fabs(acc - want.accepted_um) <= kBandUm;
      if (same_outcome && same_command && same_lambda && same_contacts && close_current && close_accepted) {
        ++agree;
      } else {
        ADD_FAILURE() << "trial " << n << " rho " << rho << ": core " << core::FilterOutcomeName(got.outcome) << " ("
                      << got.command_um.x << "," << got.command_um.y << "," << got.command_um.z << ") λ "
                      << got.lambda.x << got.lambda.y << got.lambda.z << " contacts " << got.contact_spheres << " f "
                      << got.current.manipulator_um << "->" << got.accepted.manipulator_um << "; reference "
                      << core::FilterOutcomeName(want.outcome) << " (" << want.command_um.x << "," << want.command_um.y
                      << "," << want.command_um.z << ") λ " << want.lambda.x << want.lambda.y << want.lambda.z
                      << " contacts " << want.contact_spheres << " f " << want.current_um << "->" << want.accepted_um
                      << "; gaps k " << want.margins.k_gap_um << " estimates " << want.margins.estimate_gap_um
                      << " face " << want.margins.face_gap_um << " k " << t.k_um;
        if (compared - in_band - agree > 10) return;
      }
    }
  }
  std::printf("reference comparison: %d trials, %d in the band (%.2f%%), %d of %d outside agree; outcomes:", compared,
              in_band, 100.0 * in_band / compared, agree, compared - in_band);
  for (const auto& [o, count] : outcomes) std::printf(" %s %d", core::FilterOutcomeName(o), count);
  std::printf("\n");
  EXPECT_EQ(agree, compared - in_band);
  EXPECT_EQ(unsafe, 0);
  EXPECT_LT(in_band, compared / 50);  // the band is narrow: under 2 % of the trials (measured 0.07 %)
  // Every decision class is exercised.
  for (const FilterOutcome o : {FilterOutcome::kFree, FilterOutcome::kBackOut, FilterOutcome::kStuck,
                                FilterOutcome::kSlid, FilterOutcome::kSlipBlocked, FilterOutcome::kRecheckFailed}) {
    EXPECT_GT(outcomes[o], 100) << core::FilterOutcomeName(o);
  }
}

TEST(ReferenceComparison, StickyDecisionsAgainstExactDistances) {
  const ref::Scene scene = MakeScene();
  std::mt19937_64 rng(0x92u);
  const core::VoxelGridGeometry g = Grid(150000, 20000);
  const ref::OwnedMap owned = ref::BuildMap(scene, g);
  const core::VoxelMapView map = owned.View();
  const ref::RefMap exact(scene, g, /*quantised=*/false);
  const double band = g.code_step_um + kBandUm;
  int compared = 0, in_band = 0, agree = 0, back_out_region = 0;
  std::map<FilterOutcome, int> outcomes;
  for (int n = 0; n < 8000; ++n) {
    Trial t = MakeTrial(rng, n % 2 == 1);
    t.link = 0;  // the sticky link
    core::TranslateOneLink motion{t.poses.data(), 2, t.link};
    core::PoseProvider provider(motion);
    core::FilterWorkspace ws{};
    core::ClearanceEvaluator clearance(map, t.model, core::ClearancePath::kExact);
    const core::FilterResult got =
        core::FilterCommand(clearance, t.poses.data(), t.command, {t.k_um, t.link}, provider, ws);
    std::vector<ref::RefPose> rposes;
    for (std::size_t l = 0; l < t.spheres.size(); ++l) rposes.push_back(ref::FromCore(t.poses[l]));
    const ref::RefFilterResult want = ref::RefFilterCommand(
        exact, ref::FromCore(t.model), rposes, ref::ToRef(t.command), t.k_um, 0, ref::TranslateOneLinkRef(rposes, 0));
    ++compared;
    ++outcomes[got.outcome];
    // The core never reports more than the exact-distance reference.
    const double cur = FixedAsRef(got.current.manipulator_um);
    if (want.margins.face_gap_um >= kBandUm) {
      ASSERT_LE(cur, want.current_um + 1e-6) << n;
      ASSERT_GE(cur, want.current_um - band) << n;
    }
    if (want.current_um < t.k_um + band) {
      ++back_out_region;
      continue;
    }
    if (std::fabs(want.candidate_um - t.k_um) < band || want.margins.face_gap_um < kBandUm) {
      ++in_band;
      continue;
    }
    if (got.outcome == want.outcome) {
      ++agree;
    } else {
      ADD_FAILURE() << "trial " << n << ": core " << core::FilterOutcomeName(got.outcome) << ", reference "
                    << core::FilterOutcomeName(want.outcome);
    }
  }
  const int decided = compared - back_out_region - in_band;
  std::printf(
      "exact-distance sticky comparison: %d trials, %d below k + band at X_m (not compared), %d in the band"
      " of delta + 2 um, %d of %d agree; outcomes:",
      compared, back_out_region, in_band, agree, decided);
  for (const auto& [o, count] : outcomes) std::printf(" %s %d", core::FilterOutcomeName(o), count);
  std::printf("\n");
  EXPECT_EQ(agree, decided);
  EXPECT_GT(decided, 1000);
  EXPECT_LT(in_band, decided / 10);
  EXPECT_GT(outcomes[FilterOutcome::kStuck], 100);
  EXPECT_GT(outcomes[FilterOutcome::kFree], 100);
}

}  // namespace
