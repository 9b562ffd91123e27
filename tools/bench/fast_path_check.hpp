// core/clearance's per-sphere loop has a fast path that must give exactly
// what the plain formula SphereClearanceUm(map, Apply(pose, c), r) gives
// (core/clearance/clearance.cpp explains why it does). The benchmark checks
// that claim on its own scene and on adversarial random maps, poses and
// spheres (extreme translations, rotations beyond the fast path's bound,
// centres and radii across int32), before it times anything.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/cycle/cycle_types.hpp"
#include "tools/bench/scene.hpp"

namespace tools::bench {

struct FastPathCheck {
  std::size_t spheres_compared = 0;
  std::size_t mismatches = 0;
  std::size_t in_map = 0;  // compared spheres whose centre is in the map
  std::string first_mismatch;
};

FastPathCheck CheckClearanceFastPath(const Scene& scene, const std::vector<core::JointAngles>& configurations,
                                     std::size_t random_cases, unsigned seed);

}  // namespace tools::bench
