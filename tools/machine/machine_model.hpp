// Machine description (JSON) -> the kinematic parameters and the sphere
// model that go into the table image (method §2 "spherical model"). The
// format is documented in docs/machine-format.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/kinematics/excavator_params.hpp"
#include "tools/tables/image_writer.hpp"

namespace tools::machine {

struct LinkReport {
  std::string name;
  std::size_t sphere_count = 0;
  double beta_m = 0;            // measured overapproximation: farthest sphere surface point beyond the geometry
  double coverage_gap_m = 0;    // largest distance of a sampled geometry point outside the union (0 = covered)
  std::size_t samples = 0;      // surface points checked for coverage
};

struct GeneratedMachine {
  std::string name;                // machine name (<= 24 bytes)
  std::uint32_t machine_id = 0;    // Fnv1a32 of the file's canonical JSON dump
  core::ExcavatorParams kinematics{};  // base pose zero: the site places the machine
  std::vector<ImageLink> links;    // in core::LinkId order: tracks, house, boom, stick, bucket
  double target_accuracy_m = 0.1;  // β the generator aimed for
  double beta_max_m = 0;           // worst β over all links
  double suggested_k_m = 0;        // the description's default minimum clearance k
  std::vector<LinkReport> reports;
};

// Loads, validates and generates. Throws ToolError with file and key for any
// bad input (unknown keys, wrong types, out-of-range values, missing STL).
// `accuracy_m` overrides the file's target accuracy when > 0.
GeneratedMachine GenerateMachine(const std::string& path, double accuracy_m = 0, bool progress = false);

}  // namespace tools::machine
