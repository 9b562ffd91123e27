#include "tools/bench/fast_path_check.hpp"

#include <algorithm>
#include <cstdint>
#include <random>

#include "core/clearance/clearance.hpp"
#include "core/kinematics/excavator_kinematics.hpp"

namespace tools::bench {
namespace {

// Compares every path of core/clearance against the plain per-sphere formula
// for one model posed by `poses`.
void Compare(const core::VoxelMapView& map, const core::ManipulatorModel& model, const core::PoseUm* poses,
             const std::string& what, FastPathCheck& out) {
  const std::uint32_t n = model.TotalSpheres();
  std::vector<std::int32_t> expected(n), fast(n);
  core::WorkCounter plain_work, fast_work, report_work, link_work;
  core::ClearanceReport expected_report{};
  expected_report.manipulator_um = INT32_MAX;
  for (auto& l : expected_report.link_um) l = INT32_MAX;
  std::uint32_t idx = 0;
  for (std::uint32_t l = 0; l < model.link_count; ++l) {
    for (std::uint32_t s = 0; s < model.links[l].sphere_count; ++s, ++idx) {
      const core::SphereUm& sphere = model.links[l].spheres[s];
      expected[idx] =
          core::SphereClearanceUm(map, core::Apply(poses[l], sphere.centre_um), sphere.radius_um, plain_work);
      expected_report.link_um[l] = std::min(expected_report.link_um[l], expected[idx]);
    }
    expected_report.manipulator_um = std::min(expected_report.manipulator_um, expected_report.link_um[l]);
  }
  core::EvaluateSphereClearances(map, model, poses, fast.data(), n, fast_work);
  core::ClearanceReport report{};
  core::EvaluateClearance(map, model, poses, report, report_work);
  out.in_map += plain_work.voxel_reads;
  auto fail = [&](const std::string& m) {
    if (out.mismatches++ == 0) out.first_mismatch = what + ": " + m;
  };
  for (std::uint32_t i = 0; i < n; ++i) {
    ++out.spheres_compared;
    if (fast[i] != expected[i]) {
      fail("sphere " + std::to_string(i) + " fast " + std::to_string(fast[i]) + " plain " +
           std::to_string(expected[i]));
    }
  }
  if (fast_work.voxel_reads != plain_work.voxel_reads || report_work.voxel_reads != plain_work.voxel_reads) {
    fail("voxel reads " + std::to_string(fast_work.voxel_reads) + "/" + std::to_string(report_work.voxel_reads) +
         " vs " + std::to_string(plain_work.voxel_reads));
  }
  if (report.manipulator_um != expected_report.manipulator_um) fail("manipulator minimum");
  for (std::uint32_t l = 0; l < core::kMaxLinks; ++l) {
    if (report.link_um[l] != expected_report.link_um[l]) fail("link " + std::to_string(l) + " minimum");
  }
  // The filter's variant: minima and marks against a threshold.
  idx = 0;
  for (std::uint32_t l = 0; l < model.link_count; ++l) {
    const std::int32_t threshold = expected_report.link_um[l] == INT32_MAX ? 0 : expected_report.link_um[l] + 50000;
    std::vector<std::uint32_t> bits((model.links[l].sphere_count + 31) / 32 + 1, 0);
    core::SphereMarks marks{threshold, bits.data(), 0};
    const std::int32_t m = core::EvaluateLinkClearance(map, model.links[l], poses[l], link_work, marks);
    const std::uint32_t count = marks.count;
    if (m != expected_report.link_um[l]) fail("EvaluateLinkClearance minimum of link " + std::to_string(l));
    std::uint32_t want = 0;
    for (std::uint32_t s = 0; s < model.links[l].sphere_count; ++s) {
      const bool below = expected[idx + s] < threshold;
      want += below ? 1 : 0;
      if (below != (((bits[s / 32] >> (s % 32)) & 1u) != 0)) fail("mark of sphere " + std::to_string(s));
    }
    if (count != want) fail("marked count of link " + std::to_string(l));
    idx += model.links[l].sphere_count;
  }
}

// The adversarial cases' random numbers: one generator, drawn in a fixed
// order, so a seed names a case set.
struct Picker {
  std::mt19937 rng;
  std::int64_t operator()(std::int64_t lo, std::int64_t hi) {
    return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
  }
};

std::int32_t ClampToI32(std::int64_t v) {
  return static_cast<std::int32_t>(std::clamp<std::int64_t>(v, INT32_MIN, INT32_MAX));
}

// A small map anywhere in ±2000 m, with random codes.
core::VoxelGridGeometry RandomGeometry(Picker& pick, std::size_t r) {
  core::VoxelGridGeometry g{};
  g.nx = static_cast<std::uint16_t>(pick(1, 6));
  g.ny = static_cast<std::uint16_t>(pick(1, 6));
  g.nz = static_cast<std::uint16_t>(pick(1, 6));
  g.voxel_um = static_cast<std::int32_t>(r % 3 == 0 ? pick(core::kMinVoxelUm, core::kMinVoxelUm + 5)
                                                    : pick(core::kMinVoxelUm, core::kMaxVoxelUm));
  g.code_step_um = static_cast<std::int32_t>(pick(core::kMinCodeStepUm, core::kMaxCodeStepUm));
  const std::int64_t span = std::int64_t{6} * g.voxel_um;
  auto origin = [&] { return static_cast<std::int32_t>(pick(-core::kMaxMapExtentUm, core::kMaxMapExtentUm - span)); };
  g.origin_um = {origin(), origin(), origin()};
  return g;
}

// The map's origin and extent per axis.
struct MapBox {
  std::int64_t origin[3];
  std::int64_t extent[3];
};

MapBox BoxOf(const core::VoxelGridGeometry& g) {
  return {{g.origin_um.x, g.origin_um.y, g.origin_um.z},
          {g.nx * std::int64_t{g.voxel_um}, g.ny * std::int64_t{g.voxel_um}, g.nz * std::int64_t{g.voxel_um}}};
}

// Modes: 0-3 aim at the map (general rotations, the identity with centres on
// the map's faces, halves of Q30 whose products land on the rounding ties);
// 4-5 spread everything over int32; 6-7 set the saturation traps: a rotation
// beyond 1 and a centre near INT32_MAX (MIN) whose saturated image, plus a
// translation near -2^31 (+2^31), lands inside the map while the exact sum
// does not.
core::PoseUm RandomPose(Picker& pick, std::size_t mode, const MapBox& box) {
  core::PoseUm pose{};
  const std::int64_t bound = mode == 4 ? (std::int64_t{3} << 30) / 2 : (std::int64_t{5} << 30) / 4;
  for (auto& row : pose.rotation.m) {
    for (auto& e : row) e = static_cast<std::int32_t>(pick(-bound, bound));
  }
  if (mode == 1 || mode >= 6) pose.rotation = core::kIdentityQ30;
  if (mode >= 6) {
    for (int d = 0; d < 3; ++d) pose.rotation.m[d][d] = static_cast<std::int32_t>(pick(core::kQ30One + 1, bound));
  }
  if (mode == 2 || mode == 3) {
    for (auto& row : pose.rotation.m) {
      for (auto& e : row) e = static_cast<std::int32_t>(pick(-2, 2) * (std::int64_t{1} << 29));
    }
  }
  std::int32_t tr[3];
  for (int d = 0; d < 3; ++d) {
    const std::int64_t o = box.origin[d], ext = box.extent[d];
    if (mode <= 3) {
      tr[d] = ClampToI32(o + pick(0, ext));
    } else if (mode <= 5) {
      tr[d] = static_cast<std::int32_t>(pick(INT32_MIN, INT32_MAX));
    } else if (mode == 6) {
      tr[d] = ClampToI32(o + pick(0, ext - 1) - INT32_MAX);
    } else {
      tr[d] = ClampToI32(o + pick(0, ext - 1) - std::int64_t{INT32_MIN});
    }
  }
  pose.translation_um = {tr[0], tr[1], tr[2]};
  return pose;
}

// One coordinate of sphere `sp` on axis d, for the mode (see RandomPose).
std::int32_t RandomCentre(Picker& pick, std::size_t mode, std::size_t sp, int d, const core::VoxelGridGeometry& g,
                          const MapBox& box, const core::PoseUm& pose) {
  const std::int64_t span = std::int64_t{6} * g.voxel_um;
  if (mode <= 3) {
    auto c = static_cast<std::int32_t>(pick(-span / 8, span / 8));
    if (mode >= 2) c |= 1;  // odd: an exact tie with a half
    const std::int32_t tr[3] = {pose.translation_um.x, pose.translation_um.y, pose.translation_um.z};
    if (mode == 1 && sp < 8) c = ClampToI32(box.origin[d] + (sp % 2 ? box.extent[d] : 0) - tr[d] + pick(-1, 1));
    return c;
  }
  if (mode <= 5) {
    switch ((sp + static_cast<std::size_t>(d)) % 4) {
      case 0: return static_cast<std::int32_t>(pick(INT32_MIN, INT32_MAX));
      case 1: return static_cast<std::int32_t>(pick(-span, 2 * span));
      // Right on a voxel boundary, or one µm either side of it.
      case 2: return static_cast<std::int32_t>(pick(0, 6) * g.voxel_um + pick(-1, 1));
      default: return static_cast<std::int32_t>(pick(-span, span));
    }
  }
  return mode == 6 ? INT32_MAX - static_cast<std::int32_t>(pick(0, 1 << 20))
                   : INT32_MIN + static_cast<std::int32_t>(pick(0, 1 << 20));
}

// 24 spheres, centres and radii across int32 as the mode asks.
std::vector<core::SphereUm> RandomSpheres(Picker& pick, std::size_t mode, const core::VoxelGridGeometry& g,
                                          const MapBox& box, const core::PoseUm& pose) {
  std::vector<core::SphereUm> spheres(24);
  for (std::size_t sp = 0; sp < spheres.size(); ++sp) {
    std::int32_t c[3];
    for (int d = 0; d < 3; ++d) c[d] = RandomCentre(pick, mode, sp, d, g, box, pose);
    spheres[sp].centre_um = {c[0], c[1], c[2]};
    spheres[sp].radius_um = sp % 7 == 0 ? static_cast<std::int32_t>(pick(INT32_MIN, INT32_MAX))
                                        : static_cast<std::int32_t>(pick(1, core::kMaxSphereRadiusUm));
  }
  return spheres;
}

}  // namespace

FastPathCheck CheckClearanceFastPath(const Scene& scene, const std::vector<core::JointAngles>& configurations,
                                     std::size_t random_cases, unsigned seed) {
  FastPathCheck out;
  const core::TablesView& t = scene.tables;
  for (std::size_t c = 0; c < configurations.size(); ++c) {
    const core::ExcavatorPoses fk = core::ForwardKinematics(t.kinematics, configurations[c]);
    Compare(t.map, t.model, fk.link, "scene configuration " + std::to_string(c), out);
  }
  // Adversarial: small maps anywhere in ±2000 m, poses with any translation
  // and rotation entries up to and beyond the fast path's bound, centres and
  // radii across int32, and points right at voxel and map boundaries.
  Picker pick{std::mt19937(seed)};
  std::vector<std::uint8_t> codes;
  for (std::size_t r = 0; r < random_cases; ++r) {
    const core::VoxelGridGeometry g = RandomGeometry(pick, r);
    codes.resize(std::size_t{g.nx} * g.ny * g.nz);
    for (auto& c : codes) c = static_cast<std::uint8_t>(pick(0, 255));
    const auto view = core::VoxelMapView::Create(g, codes.data(), codes.size());
    if (!view.ok()) continue;
    const MapBox box = BoxOf(g);
    const std::size_t mode = r % 8;
    const core::PoseUm pose = RandomPose(pick, mode, box);
    std::vector<core::SphereUm> spheres = RandomSpheres(pick, mode, g, box, pose);
    core::ManipulatorModel model{};
    model.link_count = 1;
    model.links[0] = {spheres.data(), static_cast<std::uint32_t>(spheres.size()), core::LinkMode::kSticky};
    Compare(view.value(), model, &pose, "random case " + std::to_string(r), out);
  }
  return out;
}

}  // namespace tools::bench
