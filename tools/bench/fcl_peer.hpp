// The peer: the same scene in FCL (the collision library behind MoveIt),
// with the two queries a user would pick instead of our voxel lookups:
//   Distances()        fcl::distance per sphere against every obstacle solid,
//                      the equivalent of our per-sphere clearance;
//   InflatedCollides() one boolean broadphase check (DynamicAABBTree managers)
//                      with every sphere inflated by k, the equivalent of the
//                      sticky test "f_r >= k".
// FCL stays in this file's translation unit: nothing in core, hal or
// firmware sees it.
#pragma once

#include <memory>
#include <vector>

#include "tools/bench/scene.hpp"

namespace tools::bench {

class FclPeer {
 public:
  // Builds the obstacle objects (boxes, cylinders, OBBRSS meshes) and one
  // sphere object per model sphere (plain and inflated by k_m).
  FclPeer(const Scene& scene, const std::vector<PeerSolid>& solids, double k_m);
  ~FclPeer();
  FclPeer(const FclPeer&) = delete;
  FclPeer& operator=(const FclPeer&) = delete;

  std::size_t solid_count() const;
  std::size_t triangle_count() const;

  // Moves every sphere object to its centre (and refreshes the inflated
  // broadphase); part of what one FCL check per cycle costs.
  void Place(const std::vector<WorldSphere>& spheres);

  // Per sphere: the smallest fcl::distance to any solid (sphere surface to
  // solid surface, m). Collision reads as <= 0.
  void Distances(std::vector<double>& out_m) const;

  // Any inflated sphere touching any solid.
  bool InflatedCollides() const;

  // Place() then InflatedCollides(): one sticky-equivalent check per cycle.
  bool PlaceAndCheck(const std::vector<WorldSphere>& spheres);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tools::bench
