// Regions of a link with their own, finer target accuracy β (the bucket's
// cutting edge: method §2 suggests a row of small spheres along the teeth).
//
// A region is a posed box in the link frame. Its guarantee, on top of the
// link's coverage: every sphere that meets the region reaches at most the
// region's accuracy beyond the geometry (r - depth(c) <= β_region). So no
// point of the sphere model inside the region is farther than β_region from
// the solid. A sphere that stays clear of the region may keep the link's
// accuracy.
//
// The cover meets it by construction: a candidate's excess r - d(c) is the
// link's accuracy, lowered near a finer region to what keeps the sphere clear
// of it (its distance to the box less its depth), but never below the
// region's accuracy; certificate cells and candidate centres get finer near
// the regions so that the small spheres can cover the cells there. The check
// (CheckRegions) is re-run on the emitted, µm-rounded spheres.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/model/sphere_model.hpp"
#include "tools/machine/link_geometry.hpp"

namespace tools::machine {

struct AccuracyRegion {
  std::string name;  // from the description, e.g. "teeth"
  Part box;          // a PartKind::kBox in the link frame
  double accuracy_m = 0.01;

  // Distance from p to the region's box (0 inside).
  double Distance(const Vec3& p) const;
};

// The excess r - d a sphere centred at c (depth d) may have: the link's
// accuracy, or less where a finer region is near (see above). `margin_m`
// is kept clear of every region the sphere does not enter, for rounding.
double AllowedExcessM(const std::vector<AccuracyRegion>& regions, const Vec3& c, double depth_m, double link_accuracy_m,
                      double margin_m);

// The finest certificate cell edge a cell [lo, lo + edge] needs: h far from
// every region, down to the region's accuracy / 2 near it, graded with the
// distance so that the spheres there, which get smaller towards the region,
// can still cover it.
double LocalCellEdgeM(const std::vector<AccuracyRegion>& regions, const Vec3& lo, double edge_m, double h_m);

// Each region's result on a final model.
struct RegionCheck {
  std::string name;
  double target_m = 0;              // the region's accuracy
  double beta_bound_m = 0;          // max r - depth(c) over the spheres that meet the region
  std::size_t spheres_meeting = 0;  // spheres that meet the region's box
  std::size_t violations = 0;       // of which reach beyond the target: 0 means the guarantee holds
};

// The region guarantee checked on µm spheres against the exact geometry.
std::vector<RegionCheck> CheckRegions(const LinkGeometry& geometry, const std::vector<AccuracyRegion>& regions,
                                      const std::vector<core::SphereUm>& spheres);

}  // namespace tools::machine
