// What one simulated run leaves behind, cycle by cycle: the controller's
// telemetry plus the plant's true state. The soil model, the metrics and the
// pictures all read this; nothing here feeds back into control.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/cycle/cycle_types.hpp"
#include "core/kinematics/excavator_params.hpp"
#include "core/model/sphere_model.hpp"
#include "tools/common/vec3.hpp"

namespace tools::sim {

struct TraceSample {
  core::TelemetryRecord telemetry;
  core::JointAngles actual;  // true joints (the plant), not the encoders
  Vec3 teeth_m;              // true teeth position, world frame
  double attitude_rad = 0;   // true bucket pitch φ
  std::size_t phase = 0;     // index into RunTrace::phases
};

struct PhaseInfo {
  std::string name;
  std::size_t first_cycle = 0;
  std::size_t cycle_count = 0;
};

struct RunTrace {
  std::string scenario_name;
  double period_s = 0.01;
  double k_m = 0.1;
  double approach_band_m = 0;  // the controller's fractional-λ band (0: off)
  double warning_band_m = 0;   // the warning zone above k (0: none)
  // From the table image: what bounds the clearance estimate's slack.
  double voxel_m = 0;      // ρ
  double code_step_m = 0;  // δ
  double sphere_beta_m = 0;
  core::ExcavatorParams params{};                         // from the table image
  std::vector<std::vector<core::SphereUm>> link_spheres;  // link frames, core::LinkId order
  std::vector<std::string> link_names;
  std::vector<core::LinkMode> link_modes;  // as the controller used them
  std::vector<PhaseInfo> phases;
  std::vector<TraceSample> samples;
  std::vector<std::string> log;  // the controller's log lines
  // The warning output's changes and the incursion log ("OUT ...", "INC ...",
  // hal/common/zone_lines.hpp), as a board prints them.
  std::vector<std::string> zone_lines;
};

}  // namespace tools::sim
