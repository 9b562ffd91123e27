// The machine as the station draws it: the sphere model and kinematics of
// the table image the controller runs, posed from joint angles. The view
// needs what the controller knows, so it reads the same image.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/cycle/cycle_types.hpp"
#include "tools/sim/run_trace.hpp"

namespace tools::station {

class MachineView {
 public:
  // Throws ToolError naming the file when it cannot be read or is refused.
  static MachineView Load(const std::string& image_path);

  std::uint32_t machine_id() const { return machine_id_; }
  const std::string& machine_name() const { return machine_name_; }
  double suggested_k_m() const { return suggested_k_m_; }
  std::size_t link_count() const { return trace_.link_spheres.size(); }
  const std::vector<std::string>& link_names() const { return trace_.link_names; }
  // The image's model for the trace-based tools (soil cutting).
  const sim::RunTrace& trace() const { return trace_; }

  // {machine, machine_id, k_m, links: [{name, mode, spheres: [[x, y, z, r] m, ...]}]}.
  nlohmann::json ModelJson() const;

  // The posed links at q: "L": one [r00 r01 r02 tx, r10 r11 r12 ty, r20 r21 r22 tz] (m) per link,
  // "teeth": [x, y, z] m.
  nlohmann::json PoseJson(const core::JointAngles& q) const;

 private:
  sim::RunTrace trace_;
  std::uint32_t machine_id_ = 0;
  std::string machine_name_;
  double suggested_k_m_ = 0.1;
};

}  // namespace tools::station
