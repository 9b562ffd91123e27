#include "tools/bench/conservativeness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/clearance/clearance.hpp"
#include "tools/bench/bench_report.hpp"

namespace tools::bench {

ConservativenessResult CheckConservative(const World& w, FclPeer& peer,
                                         const std::vector<core::JointAngles>& configurations) {
  ConservativenessResult r;
  const core::TablesView& t = w.scene.tables;
  const std::uint32_t n = w.scene.sphere_count();
  const double saturated_m = core::kCodeMax * t.map.geometry().code_step_um * 1e-6;
  std::vector<std::int32_t> ours(n);
  std::vector<double> fcl;
  for (std::size_t c = 0; c < configurations.size(); ++c) {
    const core::ExcavatorPoses fk = core::ForwardKinematics(t.kinematics, configurations[c]);
    core::WorkCounter work;
    core::EvaluateSphereClearances(t.map, t.model, fk.link, ours.data(), n, work);
    const std::vector<WorldSphere> spheres = PlaceSpheres(t, configurations[c]);
    peer.Place(spheres);
    peer.Distances(fcl);
    std::int32_t f_r = std::numeric_limits<std::int32_t>::max();
    for (std::uint32_t s = 0; s < n; ++s) {
      const double our_m = ours[s] * 1e-6;
      const double gap = fcl[s] - our_m;
      f_r = std::min(f_r, ours[s]);
      ++r.spheres_checked;
      // 1 µm: our value is an integer count of µm, FCL's a double.
      if (our_m > fcl[s] + 1e-6) {
        if (r.violations++ == 0) {
          r.first_violation = "configuration " + std::to_string(c) + " sphere " + std::to_string(s) + ": ours " +
                              Fmt("%.6f", our_m) + " m > FCL " + Fmt("%.6f", fcl[s]) + " m";
        }
      }
      r.smallest_margin_m = std::min(r.smallest_margin_m, gap);
      // The gap means something only where the error budget applies: FCL
      // sees no contact (by a millimetre: FCL's mesh distance for a sphere
      // touching the surface can come out a hair above 0), and the code is
      // neither 0 (inside) nor saturated.
      const double code_m = our_m + t.map.half_diagonal_um() * 1e-6 + spheres[s].radius_m;
      const bool meaningful =
          ours[s] != core::kOutsideMapClearanceUm && fcl[s] > 1e-3 && code_m > 1e-9 && code_m < saturated_m - 1e-9;
      if (meaningful && gap > r.largest_gap_m) {
        r.largest_gap_m = gap;
        r.largest_gap_where = "configuration " + std::to_string(c) + ", link " + std::to_string(spheres[s].link) +
                              ", sphere " + std::to_string(s) + " (ours " + Fmt("%.3f", our_m) + " m, FCL " +
                              Fmt("%.3f", fcl[s]) + " m)";
      }
    }
    const bool fcl_collides = peer.InflatedCollides();
    const bool ours_below_k = f_r < static_cast<std::int32_t>(std::lround(w.scene.k_m * 1e6));
    if (fcl_collides && !ours_below_k) ++r.boolean_disagreements;
    ++r.configurations;
  }
  return r;
}

std::string ConservativenessSection(const World& w, const std::vector<core::JointAngles>& configurations,
                                    CheckTally& checks) {
  std::ostringstream mc;
  mc << "\n## Conservativeness against FCL's exact distances\n\n";
  for (const auto& [label, peer] : {std::pair<std::string, FclPeer*>{"primitives (P)", w.peer.get()},
                                    std::pair<std::string, FclPeer*>{"meshes (M)", w.mesh_peer.get()},
                                    std::pair<std::string, FclPeer*>{"fine meshes (F)", w.fine_peer.get()}}) {
    // The fine meshes cost FCL about a second per configuration: the cases only.
    const bool fine = peer == w.fine_peer.get();
    const ConservativenessResult cons = CheckConservative(
        w, *peer,
        fine ? std::vector<core::JointAngles>(configurations.begin(), configurations.begin() + 4) : configurations);
    mc << "- FCL " << label << ": " << cons.spheres_checked << " sphere clearances at " << cons.configurations
       << (fine ? " configurations (the cases)" : " configurations (the cases and seeded random ones)")
       << ": violations (ours > FCL) " << cons.violations << "; smallest margin FCL − ours "
       << Fmt("%.4f", cons.smallest_margin_m) << " m; largest gap (FCL > 1 mm, code neither 0 nor saturated) "
       << Fmt("%.4f", cons.largest_gap_m) << " m at " << cons.largest_gap_where
       << "; configurations where FCL's inflated check collides but ours says f_r >= k: " << cons.boolean_disagreements
       << "\n";
    checks.Require(cons.violations == 0, "FCL " + label + ": our clearance <= FCL's exact distance for every sphere (" +
                                             cons.first_violation + ")");
    checks.Require(cons.boolean_disagreements == 0,
                   "FCL " + label + ": its inflated check never finds a contact ours misses");
  }
  const core::VoxelGridGeometry& g = w.scene.tables.map.geometry();
  mc << "- the error budget of the estimate (core/clearance/clearance.hpp): ρ√3 + δ + 1 µm = "
     << Fmt("%.4f", (std::sqrt(3.0) * g.voxel_um + g.code_step_um + 1) * 1e-6)
     << " m, plus the map's measured slack beyond δ\n";
  return mc.str();
}

}  // namespace tools::bench
