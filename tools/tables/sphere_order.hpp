// The order of a link's spheres in the table image. The core's cluster
// culling (core/clearance/cluster_bounds.hpp) bounds groups of kClusterSize
// consecutive spheres by one sphere, so consecutive spheres should be close:
// a scattered group gets a large bound, which is rarely culled. Any order is
// correct; this one only makes the cycle cheaper.
#pragma once

#include <cstddef>
#include <vector>

#include "core/model/sphere_model.hpp"

namespace tools {

// A permutation of `spheres`: split recursively along the longest axis of
// the centres' box, at the multiple of `leaf` nearest the median, until
// groups of at most `leaf` spheres remain; those keep their input order.
// Deterministic (ties broken by input index). leaf must be >= 1.
std::vector<core::SphereUm> ClusterOrder(const std::vector<core::SphereUm>& spheres, std::size_t leaf);

}  // namespace tools
