// A double-precision reference of method §2–3, for host tests only: the
// clearance table (§2, Table 1) and the sticky (§3.1, with our back-out rule)
// and slippery (§3.2, with the whole-manipulator re-check) filters, written
// independently of core/ from the method text, with distances taken from an
// analytic scene instead of a table.
//
// D(v) is the exact distance from the voxel centre to the scene, quantised
// like the core's codes (floor(d / δ) * δ, at most 255 δ), or left exact
// (quantised = false). f_p(p) = D(V(p)) - ρ√3/2 with the exact irrational
// half-diagonal; a point outside the grid has clearance -infinity.
//
// Every decision the reference takes is a comparison of two clearances (or
// of a clearance and k). It records the smallest gap among them, and the
// smallest distance of any located point to a voxel face; tests use these to
// tell a genuine disagreement from one inside the documented band, where
// the core's integer rounding (ceil of ρ√3/2, µm positions) may tip it.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/filter/filter.hpp"
#include "core/model/sphere_model.hpp"
#include "host_tests/reference/analytic_scene.hpp"

namespace ref {

struct RefPose {
  double r[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Vec3 t;
};

// The Q30 entries as exact doubles (m / 2^30).
RefPose FromCore(const core::PoseUm& pose);
Vec3 Apply(const RefPose& pose, const Vec3& local);

struct RefSphere {
  Vec3 centre_um;  // link frame
  double radius_um = 0;
};

struct RefLink {
  std::vector<RefSphere> spheres;
  core::LinkMode mode = core::LinkMode::kSticky;
};

using RefModel = std::vector<RefLink>;
RefModel FromCore(const core::ManipulatorModel& model);

// Tracks how close the reference's decisions came to flipping.
//   k_gap_um: min |f - k| over the comparisons of a clearance with k.
//   estimate_gap_um: min |a - b| over comparisons of two clearances
//     (candidate vs current f_r); exact ties are left out. With a quantised
//     map both sides are (integer - ρ√3/2), so this gap is an integer and
//     the core, which subtracts its own constant from both, decides alike.
//   face_gap_um: min distance of a located point to a voxel face (0, a
//     point exactly on a face, is exact in both and left out).
struct Margins {
  double k_gap_um = kInf;
  double estimate_gap_um = kInf;
  double face_gap_um = kInf;
  void CompareToK(double f, double k);
  void CompareEstimates(double a, double b);
  void Face(double gap_um);
};

class RefMap {
 public:
  // D from the scene's exact distance at each voxel centre.
  RefMap(const Scene& scene, const core::VoxelGridGeometry& geometry, bool quantised);
  // D = code * δ from explicit codes (x fastest), for hand-built maps.
  RefMap(const core::VoxelGridGeometry& geometry, std::vector<std::uint8_t> codes);

  const core::VoxelGridGeometry& geometry() const { return g_; }
  double half_diagonal_um() const { return half_diagonal_um_; }

  // The voxel containing p; false outside the grid. Records the face gap.
  bool Locate(const Vec3& p, std::int64_t v[3], Margins* margins) const;
  // D(v) in µm; 0 outside the grid (no known clearance).
  double D(std::int64_t i, std::int64_t j, std::int64_t k) const;
  // f_p of method §2; -infinity outside the grid.
  double PointClearanceUm(const Vec3& p, Margins* margins) const;
  // f_s = f_p(c) - r, computed as (D - r) - ρ√3/2 so that spheres with
  // equal D - r get bit-identical clearances (ties stay ties).
  double SphereClearanceUm(const Vec3& c, double r_um, Margins* margins) const;

 private:
  const Scene* scene_;
  std::vector<std::uint8_t> codes_;
  core::VoxelGridGeometry g_;
  bool quantised_;
  double half_diagonal_um_;
};

struct RefLambda {
  bool x = true;
  bool y = true;
  bool z = true;
};

// Method §3.2, Figure 4, for a sphere whose centre is in voxel v: faces,
// then edges and the corner among surviving components; a colliding
// combination keeps its largest component, the first of equal ones (x, y, z).
RefLambda RefSlipperyMask(const RefMap& map, const std::int64_t v[3], const Vec3& d_um);

struct RefClearance {
  double manipulator_um = kInf;
  std::vector<double> link_um;
  std::vector<std::vector<double>> sphere_um;  // [link][sphere]
};

RefClearance Evaluate(const RefMap& map, const RefModel& model, const std::vector<RefPose>& poses, Margins* margins);

// Poses of every link for a translation of the commanded link
// (with_rotation as in core::PoseProvider); false if unrealisable.
using RefPoseProvider = std::function<bool(const Vec3& t_um, bool with_rotation, std::vector<RefPose>& out)>;

// The provider matching core::TranslateOneLink.
RefPoseProvider TranslateOneLinkRef(const std::vector<RefPose>& current, std::size_t link);

struct RefFilterResult {
  core::FilterOutcome outcome = core::FilterOutcome::kFree;
  RefLambda lambda;
  Vec3 command_um;
  double current_um = 0;    // f_r at X_m
  double candidate_um = 0;  // f_r at X_m + ΔX_I (as commanded)
  double accepted_um = 0;   // f_r where the result leaves the machine
  std::uint32_t contact_spheres = 0;
  Margins margins;
};

RefFilterResult RefFilterCommand(const RefMap& map, const RefModel& model, const std::vector<RefPose>& current,
                                 const Vec3& command_um, double k_um, std::size_t commanded_link,
                                 const RefPoseProvider& poses_for);

}  // namespace ref
