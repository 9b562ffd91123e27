// Machine description (JSON) -> the kinematic parameters and the sphere
// model that go into the table image (method §2 "spherical model"). The
// format is documented in docs/machine-format.md; the coverage certificate
// and the β bound in tools/machine/sphere_cover.hpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/kinematics/excavator_params.hpp"
#include "core/model/sphere_model.hpp"
#include "tools/machine/accuracy_regions.hpp"
#include "tools/machine/link_geometry.hpp"
#include "tools/tables/image_writer.hpp"

namespace tools::machine {

struct LinkReport {
  std::string name;
  std::size_t sphere_count = 0;
  double beta_m = 0;                  // farthest sphere surface point beyond the geometry: rigorous upper bound
  double beta_sampled_m = 0;          // the same, measured on 256 sampled points per sphere (a lower estimate)
  double coverage_gap_m = 0;          // largest distance of a sampled geometry point outside the union (0 = covered)
  std::size_t samples = 0;            // surface and interior points checked for coverage
  std::size_t certificate_cells = 0;  // cells of the exact coverage certificate
  std::size_t uncovered_cells = 0;    // certificate cells no sphere contains (0 = coverage proven)
  std::size_t fallback_spheres = 0;   // spheres added for cells no candidate reached
  core::LinkMode mode = core::LinkMode::kSticky;
  std::vector<RegionCheck> regions;  // per accuracy region: its β bound; every one holds (0 violations)
};

struct GeneratedMachine {
  std::string name;                    // machine name (<= 24 bytes)
  std::uint32_t machine_id = 0;        // Fnv1a32 of the file's canonical JSON dump
  core::ExcavatorParams kinematics{};  // base pose zero: the site places the machine
  std::vector<ImageLink> links;        // in core::LinkId order: tracks, house, boom, stick, bucket
  double target_accuracy_m = 0.1;      // β the generator aimed for
  double beta_max_m = 0;               // worst β over all links
  double suggested_k_m = 0;            // the description's default minimum clearance k
  std::vector<LinkReport> reports;
  std::size_t TotalSpheres() const;
};

// Loads, validates and generates. Throws ToolError with file and key for any
// bad input (unknown keys, wrong types, out-of-range values, missing STL, a
// link with no parts or whose parts yield no spheres).
// `accuracy_m` overrides the file's target accuracy when > 0.
GeneratedMachine GenerateMachine(const std::string& path, double accuracy_m = 0, bool progress = false);

// The link names, in core::LinkId order, as they appear in the file and the image.
inline constexpr const char* kLinkNames[core::kExcavatorLinkCount] = {"tracks", "house", "boom", "stick", "bucket"};

// Accepted range of the target accuracy (m): finer would need more spheres
// than the controller holds; coarser is no model at all.
inline constexpr double kMinAccuracyM = 0.02;
inline constexpr double kMaxAccuracyM = 1.0;
// An accuracy region may ask for less (it is small: its cells are few), and
// a link has at most this many.
inline constexpr double kMinRegionAccuracyM = 0.005;
inline constexpr std::size_t kMaxAccuracyRegions = 8;

struct LinkDescription {
  std::string name;
  core::LinkMode mode = core::LinkMode::kSticky;
  LinkGeometry geometry;
  std::vector<AccuracyRegion> regions;  // "accuracy_regions": finer target β in parts of the link
};

// A parsed and validated description, before sphere generation.
struct MachineDescription {
  std::string path;
  std::string name;
  std::uint32_t machine_id = 0;
  double target_accuracy_m = 0.10;
  double suggested_k_m = 0.10;
  core::ExcavatorParams kinematics{};
  std::vector<LinkDescription> links;  // core::LinkId order
};

MachineDescription LoadMachineDescription(const std::string& path);
MachineDescription ParseMachineDescription(const std::string& json_text, const std::string& path_for_errors);
// The generation step of GenerateMachine(path) for a parsed description.
GeneratedMachine GenerateMachine(const MachineDescription& description, double accuracy_m = 0, bool progress = false);

// Degrees to a binary angle; ±180 map to the extreme representable angles
// (so [-180, 180] means "no limit").
core::BinaryAngle AngleFromDegrees(double degrees);

}  // namespace tools::machine
