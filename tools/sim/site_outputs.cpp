#include "tools/sim/site_outputs.hpp"

#include "tools/sim/dig_metrics.hpp"
#include "tools/sim/pictures.hpp"
#include "tools/sim/shape_metrics.hpp"
#include "tools/sim/soil.hpp"
#include "tools/site/site.hpp"

namespace tools::sim {

void AddSiteOutputs(const RunTrace& trace, const ReportOptions& options, RunReport& report) {
  const site::Site site = site::LoadSite(options.site_path);
  SoilModel soil(site);
  soil.CutAlong(trace);
  const DigMetrics dig = ComputeDigMetrics(trace, site, soil);
  report.have_dig = true;
  report.dug_beyond_m3 = dig.soil.beyond_m3;
  report.dug_beyond_tolerance_m3 = dig.soil.beyond_tolerance_m3;
  report.target_m3 = dig.soil.target_m3;
  report.removed_target_m3 = dig.soil.target_removed_m3;
  report.target_fraction = dig.soil.target_fraction;
  report.sticky_min_true_clearance_m = dig.run.sticky_min_true_m;
  report.max_teeth_penetration_m = dig.run.max_teeth_penetration_m.value_or(0.0);
  report.shape = ComputeShapeMetrics(trace, site, soil);
  if (!options.out_dir.empty()) {
    WriteDigMetricsJson(options.out_dir + "/dig_metrics.json", dig);
    report.files.push_back(options.out_dir + "/dig_metrics.json");
    if (options.pictures) {
      for (const auto& f : WritePictures(trace, site, soil, options.out_dir)) report.files.push_back(f);
    }
  }
}

}  // namespace tools::sim
