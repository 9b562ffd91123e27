// The octree of coverage-certificate cells (sphere_cover.hpp explains the
// certificate). The link's bounding box is cut into root cells of 2^3
// finest cells across; a cell the surface crosses is split down to edge h,
// a cell wholly inside stays large unless it is near the surface. Each leaf
// holds the points whose convex hull contains the cell's part of the solid.
//
// Each node keeps the tight box of the certificate points below it, how many
// of its leaves are still uncovered and their summed weight, so that a
// ball's gain is counted without visiting every cell it contains.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tools/machine/accuracy_regions.hpp"
#include "tools/machine/link_geometry.hpp"
#include "tools/machine/triangle_clip.hpp"

namespace tools::machine {

class CellTree {
 public:
  struct Node {
    Vec3 bmin, bmax;  // tight box of the certificate points below (inside the cell)
    std::int32_t parent = -1;
    std::uint32_t child_first = 0;
    std::uint32_t child_count = 0;
    std::int32_t leaf = -1;
    std::uint32_t uncovered = 0;
    double weight = 0;  // summed weight of the uncovered leaves below
  };
  struct Leaf {
    std::uint32_t node = 0;
    std::uint32_t key_first = 0;
    std::uint32_t key_count = 0;  // 0: the cell is inside the solid; its 8 corners are the points
    Vec3 mean;                    // centroid of the points: inside their hull
    double reach = 0;             // distance from the centroid to the farthest point
  };

  // Cells of edge h (m) at the surface of g's outer polyhedra, finer near
  // the accuracy regions (LocalCellEdgeM; the tree keeps a reference).
  CellTree(const LinkGeometry& g, double h, const std::vector<AccuracyRegion>& regions = {});

  std::size_t leaf_count() const { return leaves_.size(); }
  std::size_t node_count() const { return nodes_.size(); }
  std::size_t point_count() const;
  std::size_t uncovered() const { return uncovered_total_; }
  const std::vector<Leaf>& leaves() const { return leaves_; }

  // The ball's cover, compactly: the largest nodes whose points all lie in
  // it, and the single leaves it covers under nodes it only overlaps.
  std::vector<std::uint32_t> CoverList(const Vec3& c, double rr) const;

  // Every leaf under the nodes of a cover list.
  std::vector<std::uint32_t> Leaves(const std::vector<std::uint32_t>& list) const;

  // Leaf weight = 1 / (number of candidates covering it)^power: the greedy
  // step then favours cells few candidates can cover (edges, corners, thin
  // features) over the easy ones.
  void SetWeights(const std::vector<std::vector<std::uint32_t>>& lists, double power);

  // Weight of the still uncovered leaves of a cover list.
  double Gain(const std::vector<std::uint32_t>& list) const;

  // Marks the uncovered leaves of a cover list as covered by `sphere`.
  std::uint32_t Mark(const std::vector<std::uint32_t>& list, std::int32_t sphere);

  bool Covered(std::uint32_t leaf) const { return covered_by_[leaf] >= 0; }
  std::vector<std::uint32_t> UncoveredLeaves() const;

  // Whether every point of a leaf lies in the ball (c, sqrt(rr2)).
  bool LeafCovered(std::uint32_t leaf, const Vec3& c, double rr2) const;

  // A ball around a leaf's points: their box centre and farthest distance.
  void LeafBall(std::uint32_t leaf, Vec3& centre, double& radius) const;

 private:
  void CollectTriangles();
  std::vector<std::vector<std::uint32_t>> BinTrianglesByRoot() const;
  void BuildRoots(const std::vector<std::vector<std::uint32_t>>& bins);
  void LinkParentsAndCountLeaves();

  std::size_t RootIndex(int x, int y, int z) const { return static_cast<std::size_t>((z * ny_ + y) * nx_ + x); }
  void RootRange(const Vec3& lo, const Vec3& hi, int* r0, int* r1) const;
  template <class F>
  void ForRoots(const Vec3& c, double rr, F&& f) const;

  void AddUp(std::uint32_t node, double w);
  void ListAt(std::uint32_t i, const Vec3& c, double rr2, std::vector<std::uint32_t>& out) const;
  void LeavesUnder(std::uint32_t i, std::vector<std::uint32_t>& out) const;
  void UncoveredUnder(std::uint32_t i, std::vector<std::uint32_t>& out) const;

  std::int32_t NewLeaf(const Vec3& lo, double edge, std::uint32_t key_first, std::uint32_t key_count);
  // Builds the subtree of one cell; -1 when the cell misses the solid.
  std::int32_t Build(const Vec3& lo, double edge, const std::vector<std::uint32_t>& candidates);
  std::int32_t BuildFinestSurfaceLeaf(const Vec3& lo, double edge, const std::vector<std::uint32_t>& tris);
  std::int32_t NewInnerNode(const std::int32_t* kids, int kid_count);

  const LinkGeometry& g_;
  double h_;
  std::vector<AccuracyRegion> regions_;
  double root_edge_ = 0;
  Vec3 origin_;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<SurfaceTriangle> tris_;
  std::vector<std::int32_t> roots_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> children_;
  std::vector<Leaf> leaves_;
  std::vector<Vec3> keys_;
  std::vector<std::int32_t> covered_by_;
  std::vector<double> leaf_weight_;
  std::size_t uncovered_total_ = 0;
};

}  // namespace tools::machine
