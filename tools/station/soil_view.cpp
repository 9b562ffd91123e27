#include "tools/station/soil_view.hpp"

#include <cmath>

#include "core/kinematics/excavator_kinematics.hpp"

namespace tools::station {
namespace {

int Mm(double z_m) { return static_cast<int>(std::lround(z_m * 1e3)); }

sim::SoilOptions ViewOptions() {
  sim::SoilOptions o;
  o.cell_m = kViewSoilCellM;
  // Sites larger than this are drawn without a soil surface (the caller catches the error).
  o.max_cells = 4'000'000;
  return o;
}

}  // namespace

SoilView::SoilView(const site::Site& site, const MachineView& machine) : machine_(machine), soil_(site, ViewOptions()) {
  for (const double z : soil_.Heights()) shown_mm_.push_back(Mm(z));
}

nlohmann::json SoilView::InitialJson() const {
  const sim::SoilGrid& g = soil_.Grid();
  return {{"x0", g.x0_m}, {"y0", g.y0_m}, {"cell", g.cell_m}, {"nx", g.nx}, {"ny", g.ny}, {"z", shown_mm_}};
}

nlohmann::json SoilView::Advance(const std::vector<ViewSample>& moments) {
  nlohmann::json changed = nlohmann::json::array();
  if (moments.empty()) return changed;
  sim::RunTrace trace;
  trace.scenario_name = "station view";
  trace.params = machine_.trace().params;
  trace.link_spheres = machine_.trace().link_spheres;
  trace.link_names = machine_.trace().link_names;
  trace.link_modes = machine_.trace().link_modes;
  // The last moment of the previous call joins the sweeps.
  if (last_) trace.samples.push_back(*last_);
  for (const ViewSample& m : moments) {
    sim::TraceSample s;
    s.actual = m.measured;
    const core::ExcavatorPoses fk = core::ForwardKinematics(trace.params, m.measured);
    s.teeth_m = {fk.teeth_um.x * 1e-6, fk.teeth_um.y * 1e-6, fk.teeth_um.z * 1e-6};
    trace.samples.push_back(s);
  }
  last_ = trace.samples.back();
  soil_.CutAlong(trace);
  const std::vector<double>& z = soil_.Heights();
  for (std::size_t i = 0; i < z.size(); ++i) {
    const int mm = Mm(z[i]);
    if (mm == shown_mm_[i]) continue;
    shown_mm_[i] = mm;
    changed.push_back({i, mm});
  }
  return changed;
}

}  // namespace tools::station
