// What the page fetches once: the machine, the site and the soil
// (/api/config), the site's glTF (/api/site.gltf) and the recorded run
// (/api/replay). Built at start-up from the files the command line names.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/site/site.hpp"
#include "tools/station/machine_view.hpp"
#include "tools/station/station_options.hpp"

namespace tools::station {

struct StationData {
  MachineView machine;
  std::optional<site::Site> site;
  double k_m = 0.1;
  std::string config_json;
  std::string site_gltf;    // "" without a site or obstacles
  std::string replay_json;  // "" without --replay
};

// Throws ToolError naming the file at fault.
std::unique_ptr<StationData> LoadStationData(const StationOptions& options);

}  // namespace tools::station
