#include "tools/sim/site_outputs.hpp"

namespace tools::sim {

// Placeholder until the soil model and site library land: no dig metrics.
void AddSiteOutputs(const RunTrace& /*trace*/, const ReportOptions& /*options*/, RunReport& report) {
  report.have_dig = false;
}

}  // namespace tools::sim
