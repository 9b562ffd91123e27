// The checks of a sphere model against its link (sphere_cover.hpp explains
// the certificate and β): the coverage certificate re-run on emitted
// spheres, and the independent sampled checks the tests also use.
#pragma once

#include <cstddef>
#include <vector>

#include "core/model/sphere_model.hpp"
#include "tools/machine/cell_tree.hpp"
#include "tools/machine/link_geometry.hpp"

namespace tools::machine {

inline constexpr double kUmPerMetre = 1e6;

// A µm sphere's centre in metres.
Vec3 SphereCentreM(const core::SphereUm& s);

// Leaves of the tree that none of the (µm) spheres contains whole.
std::size_t UncoveredCertificateLeaves(const CellTree& tree, const std::vector<core::SphereUm>& spheres);

// Re-runs the coverage certificate (cells of edge cell_m) on given spheres:
// the number of cells no single sphere contains. 0 proves coverage.
std::size_t CertificateGaps(const LinkGeometry& geometry, const std::vector<core::SphereUm>& spheres, double cell_m);

// Independent checks, also used by the tests.
// Largest distance by which any point lies outside the union of spheres (0
// when all are inside).
double CoverageGap(const std::vector<core::SphereUm>& spheres, const std::vector<Vec3>& points);
// Points inside the geometry on a lattice of the given spacing.
std::vector<Vec3> SampleInterior(const LinkGeometry& geometry, double spacing_m);
// Max over spheres and `directions` sampled surface points of the exact
// distance to the geometry.
double SampledBeta(const LinkGeometry& geometry, const std::vector<core::SphereUm>& spheres, int directions);
// Max over spheres of r - Depth(centre) (or r + Distance(centre) for a
// centre outside): the rigorous bound.
double BetaBound(const LinkGeometry& geometry, const std::vector<core::SphereUm>& spheres);

}  // namespace tools::machine
