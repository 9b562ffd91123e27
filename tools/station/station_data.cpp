#include "tools/station/station_data.hpp"

#include <iostream>

#include "tools/common/tool_error.hpp"
#include "tools/station/replay.hpp"
#include "tools/station/site_gltf.hpp"
#include "tools/station/soil_view.hpp"

namespace tools::station {
namespace {

// The soil as the replay cuts it: the cells that changed, every this many seconds of the run.
constexpr double kReplaySoilStepS = 0.2;

std::string ReplayJson(const StationData& d, const std::string& path) {
  const Recording r = LoadRecording(path, d.machine.link_count());
  nlohmann::json samples = nlohmann::json::array();
  for (const ViewSample& s : r.samples) samples.push_back(SampleJson(s, d.machine));
  nlohmann::json soil = nlohmann::json::array();
  if (d.site) try {
      SoilView view(*d.site, d.machine);
      std::vector<ViewSample> chunk;
      double chunk_start = r.samples.front().time_s;
      for (std::size_t i = 0; i < r.samples.size(); ++i) {
        chunk.push_back(r.samples[i]);
        if (r.samples[i].time_s - chunk_start < kReplaySoilStepS && i + 1 < r.samples.size()) continue;
        nlohmann::json cells = view.Advance(chunk);
        if (!cells.empty()) soil.push_back({{"i", i}, {"cells", std::move(cells)}});
        chunk.clear();
        chunk_start = r.samples[i].time_s;
      }
    } catch (const ToolError& e) {
      std::cerr << "stickslip-station: the replay is shown without its soil: " << e.what() << "\n";
      soil = nlohmann::json::array();
    }
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash);
  const std::size_t dir_slash = dir.find_last_of('/');
  const std::string name = (dir.empty() ? "" : dir.substr(dir_slash == std::string::npos ? 0 : dir_slash + 1) + "/") +
                           path.substr(slash == std::string::npos ? 0 : slash + 1);
  nlohmann::json doc = {{"name", name},
                        {"samples", samples},
                        {"events", ReplayEvents(r)},
                        {"soil", soil},
                        {"incursions", ReplayIncursions(r, d.machine.link_names())}};
  return doc.dump();
}

}  // namespace

std::unique_ptr<StationData> LoadStationData(const StationOptions& options) {
  auto d = std::unique_ptr<StationData>(new StationData{MachineView::Load(options.tables_path), {}, 0.1, "", "", ""});
  d->k_m = options.k_m > 0 ? options.k_m : d->machine.suggested_k_m();
  nlohmann::json config = {{"model", d->machine.ModelJson()}, {"k_m", d->k_m}, {"live", options.has_peer}};
  config["machine_id"] = options.machine_id != 0 ? options.machine_id : d->machine.machine_id();
  if (!options.site_path.empty()) {
    d->site.emplace(site::LoadSite(options.site_path));
    config["site"] = d->site->name;
    if (!d->site->AllObstacles().empty()) d->site_gltf = SiteGltf(*d->site).dump();
    try {
      config["soil"] = SoilView(*d->site, d->machine).InitialJson();
    } catch (const ToolError& e) {
      // A machine or site the soil model cannot cut (no bucket edge, a huge box): drawn without soil.
      std::cerr << "stickslip-station: no soil surface in the view: " << e.what() << "\n";
    }
  }
  config["obstacles"] = !d->site_gltf.empty();
  if (!options.replay_path.empty()) {
    d->replay_json = ReplayJson(*d, options.replay_path);
    config["replay"] = true;
  } else {
    config["replay"] = false;
  }
  d->config_json = config.dump();
  return d;
}

}  // namespace tools::station
