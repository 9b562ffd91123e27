// The choice of spheres for a link (sphere_cover.hpp explains the method):
// candidate centres inside the solid, each candidate's cover of the
// certificate cells, a weighted greedy set cover, sphere for the cells no
// candidate reaches, and the removal of spheres later ones made redundant.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/model/sphere_model.hpp"
#include "tools/machine/cell_tree.hpp"
#include "tools/machine/link_geometry.hpp"

namespace tools::machine {

// Slack every certificate point keeps inside its sphere before rounding;
// rounding to µm then only enlarges spheres.
inline constexpr double kCoverMarginM = 10e-6;

struct Candidate {
  Vec3 c;
  double r;
};

// Each candidate's cover list (CellTree::CoverList), by candidate index.
using CoverLists = std::vector<std::vector<std::uint32_t>>;

// Chosen spheres and, for each, the index of its cover list.
struct Selection {
  std::vector<Candidate> spheres;
  std::vector<std::uint32_t> cover;
};

// Candidate centres: a lattice of the given spacing inside the solid, with
// radius depth + accuracy (accuracy_m already less the rounding budget;
// near a finer region the excess AllowedExcessM keeps it clear, with
// `margin_m`), minus those dominated by a neighbour within
// dominance_tolerance_m; plus, where the lattice misses a thin part, the
// centres of surface cells that are inside. Around each finer region, finer
// lattices (spacing down to its accuracy / 3) supply the small spheres.
std::vector<Candidate> CandidateCentres(const LinkGeometry& g, const CellTree& tree, double spacing_m,
                                        double accuracy_m, double dominance_tolerance_m,
                                        const std::vector<AccuracyRegion>& regions = {}, double margin_m = 0);

// Each candidate's cover, computed once, on up to 8 threads.
CoverLists ListCovers(const CellTree& tree, const std::vector<Candidate>& candidates);

// Lazy greedy set cover: takes the candidate whose uncovered cells weigh
// most until every cell is covered or no candidate gains.
Selection GreedySelect(CellTree& tree, const std::vector<Candidate>& candidates, const CoverLists& lists);

// Cells no candidate reaches (tiny features between lattice points) get a
// sphere of their own; their cover lists are appended to `lists`. Returns
// how many spheres were added.
std::size_t AddFallbackSpheres(CellTree& tree, Selection& chosen, CoverLists& lists);

// Removes spheres whose every cell another sphere also covers, smallest
// contribution first.
void PruneRedundant(const CellTree& tree, const CoverLists& lists, Selection& chosen);

// A sphere rounded to µm, outwards.
core::SphereUm RoundOutwards(const Vec3& c, double r);

}  // namespace tools::machine
