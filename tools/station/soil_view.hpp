// The soil surface as the bucket cuts it, for the view: the simulator's own
// soil model (tools/sim/soil.hpp) fed with the machine's moments as they
// come, on a coarser grid than the dig metrics use (the page draws it), and
// sent as the cells that changed.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/sim/soil.hpp"
#include "tools/site/site.hpp"
#include "tools/station/machine_view.hpp"
#include "tools/station/view_sample.hpp"

namespace tools::station {

inline constexpr double kViewSoilCellM = 0.1;

class SoilView {
 public:
  // Throws ToolError (naming the site) when the site's box does not make a grid.
  SoilView(const site::Site& site, const MachineView& machine);

  // {x0, y0, cell, nx, ny, z: [...] (mm, x fastest)}.
  nlohmann::json InitialJson() const;

  // Cuts along the moments since the last call and returns the cells that
  // changed: [[index, z_mm], ...] (empty when nothing changed).
  nlohmann::json Advance(const std::vector<ViewSample>& moments);

 private:
  const MachineView& machine_;
  sim::SoilModel soil_;
  std::vector<int> shown_mm_;  // what the page has, per cell
  std::optional<sim::TraceSample> last_;
};

}  // namespace tools::station
