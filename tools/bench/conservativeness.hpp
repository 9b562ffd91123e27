// Our clearance against FCL's exact distances: the benchmark's second,
// independent conservativeness check.
#pragma once

#include <string>
#include <vector>

#include "core/kinematics/excavator_kinematics.hpp"
#include "tools/bench/bench_world.hpp"

namespace tools::bench {

// Our clearance <= FCL's exact distance, for every sphere at every given
// configuration. Also: FCL's inflated check says "collision" only where
// ours says "below k".
struct ConservativenessResult {
  std::size_t configurations = 0;
  std::size_t spheres_checked = 0;
  std::size_t violations = 0;
  std::size_t boolean_disagreements = 0;
  double smallest_margin_m = 1e30;  // min over spheres of (FCL - ours)
  double largest_gap_m = 0;         // max of (FCL - ours) over unsaturated, in-map spheres
  std::string largest_gap_where;
  std::string first_violation;
};

ConservativenessResult CheckConservative(const World& w, FclPeer& peer,
                                         const std::vector<core::JointAngles>& configurations);

// The report's section: the check against each of the three peers (the fine
// meshes at the four cases only), each result required clean, and the
// estimate's error budget.
std::string ConservativenessSection(const World& w, const std::vector<core::JointAngles>& configurations,
                                    CheckTally& checks);

}  // namespace tools::bench
