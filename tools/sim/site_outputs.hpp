// The site-dependent part of a run's report: soil cut, dig metrics against
// the stencil, exact clearances, pictures.
#pragma once

#include "tools/sim/run_report.hpp"

namespace tools::sim {

void AddSiteOutputs(const RunTrace& trace, const ReportOptions& options, RunReport& report);

}  // namespace tools::sim
