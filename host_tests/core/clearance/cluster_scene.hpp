// Shared by the cluster-culling tests: random sphere models (in compact
// runs, as the table tools order them), random poses, and a scene with its
// exact-distance map.
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "core/clearance/clearance.hpp"
#include "core/fixed/angle.hpp"
#include "host_tests/reference/analytic_scene.hpp"

namespace cluster_test {

using core::SphereUm;
using core::Vec3Um;

struct Model {
  std::vector<std::vector<SphereUm>> links;
  core::ManipulatorModel View() const {
    core::ManipulatorModel m{};
    for (std::size_t l = 0; l < links.size(); ++l) {
      m.links[l] = {links[l].data(), static_cast<std::uint32_t>(links[l].size()),
                    l + 1 == links.size() ? core::LinkMode::kSlippery : core::LinkMode::kSticky};
    }
    m.link_count = static_cast<std::uint32_t>(links.size());
    return m;
  }
};

inline std::int32_t Uniform(std::mt19937_64& rng, std::int64_t lo, std::int64_t hi) {
  return static_cast<std::int32_t>(std::uniform_int_distribution<std::int64_t>(lo, hi)(rng));
}

// A link of `n` spheres in a blob of `extent_um` around the origin, in
// compact runs (like the tools' order) or scattered.
inline std::vector<SphereUm> RandomLink(std::mt19937_64& rng, std::size_t n, std::int32_t extent_um,
                                        std::int32_t r_max_um) {
  std::vector<SphereUm> s;
  for (std::size_t i = 0; i < n; ++i) {
    s.push_back({{Uniform(rng, -extent_um, extent_um), Uniform(rng, -extent_um, extent_um),
                  Uniform(rng, -extent_um / 4, extent_um / 4)},
                 Uniform(rng, 1, r_max_um)});
  }
  // Sorted along x: consecutive spheres are near each other, as in an image.
  std::sort(s.begin(), s.end(), [](const SphereUm& a, const SphereUm& b) { return a.centre_um.x < b.centre_um.x; });
  return s;
}

inline core::PoseUm RandomPose(std::mt19937_64& rng, const Vec3Um& around_um, std::int32_t spread_um) {
  const core::BinaryAngle yaw{static_cast<std::int32_t>(rng())};
  const core::BinaryAngle pitch{static_cast<std::int32_t>(rng())};
  core::PoseUm p{};
  p.rotation = core::Multiply(core::RotationZ(core::SinCos(yaw)), core::RotationPitchUp(core::SinCos(pitch)));
  p.translation_um = {around_um.x + Uniform(rng, -spread_um, spread_um),
                      around_um.y + Uniform(rng, -spread_um, spread_um),
                      around_um.z + Uniform(rng, -spread_um, spread_um)};
  return p;
}

// A scene with ground, a wall and a ball, and its exact-distance map (codes
// floor(d / δ): what tools/site writes with its default full refinement).
struct World {
  ref::Scene scene;
  ref::OwnedMap map;
  core::VoxelMapView view;
  Vec3Um centre_um;
};

inline World MakeWorld(std::int32_t rho_um = 150000, std::int32_t step_um = 16000) {
  World w;
  w.scene.Add(ref::HalfSpace{{0, 0, -1}, -1.0e6});                   // z <= 1 m
  w.scene.Add(ref::HalfSpace{ref::Normalised({1, 0.3, 0}), 9.0e6});  // a slanted wall
  w.scene.Add(ref::Ball{{4.0e6, 6.0e6, 3.0e6}, 0.8e6});
  const std::uint16_t n = 80;
  w.map = ref::BuildMap(w.scene, {n, n, 40, {-3000000, -3000000, 0}, rho_um, step_um});
  w.view = w.map.View();
  w.centre_um = {3000000, 3000000, 3000000};
  return w;
}

// The sphere's true clearance under the core's posed centre (µm, double).
inline double TrueClearance(const World& w, const Vec3Um& centre, std::int32_t r) {
  return w.scene.DistanceUm(ref::ToRef(centre)) - r;
}

inline Model RandomMachine(std::mt19937_64& rng, std::int32_t extent_um = 1'500'000, std::int32_t r_max_um = 300'000) {
  Model m;
  const std::size_t counts[] = {70, 45, 33, 16, 57};
  for (const std::size_t n : counts) m.links.push_back(RandomLink(rng, n, extent_um, r_max_um));
  return m;
}

}  // namespace cluster_test
