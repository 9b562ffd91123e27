// The three controller cycles the benchmarks time (docs/performance.md), found on any
// scene by driving the machine with the controller itself:
//   nominal      free motion, no contact: kFree;
//   sticky stop  the bucket configured sticky, commanded down into the
//                stencil until the filter stops it: kStuck;
//   worst case   the bucket slippery, every one of its spheres below k at the
//                candidate, Λ computed over all of them, and the re-check of
//                the whole manipulator: kSlid or kRecheckFailed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/cycle/controller.hpp"
#include "tools/bench/scene.hpp"

namespace tools::bench {

struct CycleCase {
  std::string name;
  core::ControllerConfig config{};
  core::CycleInput input{};
  core::CycleOutput output{};  // what one Step from a fresh state returned
  std::uint32_t checks = 0;    // whole-model clearance evaluations in the step
  std::string note;            // how it was constructed
};

struct Cases {
  CycleCase nominal;
  CycleCase sticky;
  CycleCase worst;
  core::JointAngles approach{};  // the free start the others were driven from
};

// Throws ToolError when a case cannot be constructed on this scene.
Cases FindCases(const Scene& scene);

// One Step from a freshly initialised controller state.
core::CycleOutput RunFresh(const Scene& scene, const CycleCase& c);

std::string DescribeJoints(const core::JointAngles& q);

// Pseudo-random configurations inside the joint limits (seeded), for the
// conservativeness check.
std::vector<core::JointAngles> RandomConfigurations(const core::ExcavatorParams& p, std::size_t count,
                                                    std::uint32_t seed);

}  // namespace tools::bench
