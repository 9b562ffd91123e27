// What stickslip-bench's pieces share: the scene, its constructed cycles and
// the three FCL peers, built once before any runs; and the tally of the
// checks the run makes.
#pragma once

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "tools/bench/cases.hpp"
#include "tools/bench/fcl_peer.hpp"
#include "tools/bench/scene.hpp"

namespace tools::bench {

// Everything a benchmark body needs, built once before any runs.
struct World {
  Scene scene;
  Cases cases;
  std::unique_ptr<FclPeer> peer;             // primitives where the site has them
  std::unique_ptr<FclPeer> mesh_peer;        // every obstacle as a BVH mesh
  std::unique_ptr<FclPeer> fine_peer;        // the meshes refined to ρ-sized triangles
  std::vector<WorldSphere> worst_spheres;    // at the worst case's measured joints
  std::vector<WorldSphere> nominal_spheres;  // at the nominal case's
};

// A failed check is named on stderr and counted; the run goes on, and exits
// 1 at the end if any failed.
class CheckTally {
 public:
  void Require(bool ok, const std::string& what) {
    if (!ok) {
      std::cerr << "CHECK FAILED: " << what << "\n";
      ++failures_;
    }
  }
  int failures() const { return failures_; }

 private:
  int failures_ = 0;
};

}  // namespace tools::bench
