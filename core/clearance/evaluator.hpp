// The clearances the cycle asks for, from one object: it holds the voxel map,
// the sphere model, the model's cluster bounds and the per-link memo, bound
// once (InitController), and answers three questions: one link, the whole
// manipulator, and where the marked contact spheres are. Which of the three
// flavours of pass it runs (exact, culled, culled through the memo) is fixed
// when it is bound, so no caller picks one.
#pragma once

#include <cstdint>

#include "core/clearance/clearance.hpp"
#include "core/clearance/cluster_bounds.hpp"
#include "core/clearance/link_memo.hpp"
#include "core/clearance/self_clearance.hpp"
#include "core/clearance/utility_clearance.hpp"
#include "core/fixed/rotation.hpp"
#include "core/kinematics/excavator_params.hpp"
#include "core/map/voxel_map.hpp"
#include "core/model/sphere_model.hpp"
#include "core/status.hpp"

namespace core {

// How a ClearanceEvaluator computes a link's value.
enum class ClearancePath : std::uint8_t {
  kExact = 0,   // every sphere read (EvaluateLinkClearance); thresholds are ignored
  kCulled,      // cluster culling (cluster_bounds.hpp): exact below the threshold
  kCulledMemo,  // culled, and a link at its remembered pose and threshold is not read again
};

class ClearanceEvaluator {
 public:
  // Bound to nothing: no links, an empty map. Constant, all zero: a static
  // ControllerState stays in .bss.
  constexpr ClearanceEvaluator() = default;
  ClearanceEvaluator(const VoxelMapView& map, const ManipulatorModel& model, ClearancePath path) {
    Bind(map, model, path);
  }

  // Binds a copy of the map view and of the model (views: the tables they
  // point into must outlive the binding), builds the model's cluster bounds
  // for the culled paths and forgets every remembered value. In place, so
  // that no temporary copy of the bounds lands on the stack.
  void Bind(const VoxelMapView& map, const ManipulatorModel& model, ClearancePath path);

  // The self-collision pairs (self_clearance.hpp: a mask in triangular
  // order; 0, the default, none). Kept across Bind.
  void SetSelfPairs(std::uint32_t pair_mask) { self_pairs_ = pair_mask; }
  std::uint32_t self_pairs() const { return self_pairs_; }

  // The buried utilities (utility_clearance.hpp), sticky for every link.
  // Kept across Bind. AddUtility refuses (false, nothing added) a capsule
  // out of range or beyond kMaxUtilityCapsules.
  void ClearUtilities() { utilities_.count = 0; }
  bool AddUtility(const CapsuleUm& capsule);
  const UtilitySet& utilities() const { return utilities_; }

  const VoxelMapView& map() const { return map_; }
  const ManipulatorModel& model() const { return model_; }
  ClearancePath path() const { return path_; }

  // Only the bucket, the tool that cuts along the stencils, reads the map's
  // fine bricks. Every other link reads the coarse bound alone: it is as
  // conservative, and a pass then looks up at most the bucket's spheres in
  // bricks, which keeps the work budget's largest step below its default
  // (core/cycle/work_budget.cpp).
  const VoxelMapView& LinkMap(std::uint32_t l) const { return l == kLinkBucket ? map_ : coarse_map_; }

  // f_m of link l posed by `pose`, on LinkMap(l). On kExact the plain value; on the culled
  // paths never above it, and on the maps tools/site writes the plain value
  // below exact_below_um and at least exact_below_um otherwise
  // (cluster_bounds.hpp). INT32_MAX for a link the model does not have.
  std::int32_t Link(std::uint32_t l, const PoseUm& pose, std::int32_t exact_below_um, WorkCounter& work);
  // The same, marking link l's spheres below marks.below_um exactly as the
  // plain pass would (a lower threshold is raised to it). Never from the
  // memo: the marks need the reads.
  std::int32_t Link(std::uint32_t l, const PoseUm& pose, std::int32_t exact_below_um, WorkCounter& work,
                    SphereMarks& marks);

  // Every link posed by poses[0 .. model().LinkCount()), and f_r: Link()
  // per link; INT32_MAX for the rest of out.link_um. And Self() and
  // FoldUtilities(). When
  // work.work_limit is reached it starts no further link (nor Self) and
  // sets work.stopped: `out` is then partial and decides nothing.
  void Manipulator(const PoseUm* poses, std::int32_t exact_below_um, ClearanceReport& out, WorkCounter& work);

  // The self-clearance of the configured pairs at `poses`: exact below
  // exact_below_um on the culled paths (at least it otherwise), exact on
  // kExact. INT32_MAX and kNoSelfPair with no pairs.
  SelfClearance Self(const PoseUm* poses, std::int32_t exact_below_um, WorkCounter& work);

  // The utilities' pass at `poses` (exact below exact_below_um on the culled
  // paths, exact on kExact): out.utility_um and utility_capsule, and each
  // link's value folded into out.link_um and out.manipulator_um, so that
  // they cover every obstacle. Sets them to none without utilities.
  void FoldUtilities(const PoseUm* poses, std::int32_t exact_below_um, ClearanceReport& out, WorkCounter& work);

  // LocateMarkedSpheres of link l (clearance.hpp): the voxels of the spheres
  // marked in `bits`, posed by `pose`, into out[0 .. located).
  // kFailedPrecondition, with nothing located, for a link the model does not
  // have.
  Status LocateContacts(std::uint32_t l, const PoseUm& pose, const std::uint32_t* bits, VoxelIndex* out,
                        std::uint32_t capacity, std::uint32_t& located) const;

 private:
  VoxelMapView map_{};
  VoxelMapView coarse_map_{};  // map_ without its bricks
  ManipulatorModel model_{};
  ClusterBounds clusters_{};  // built for model_ on the culled paths, covering no link on kExact
  LinkClearanceMemo memo_{};  // used on kCulledMemo only
  ClearancePath path_ = ClearancePath::kExact;
  std::uint32_t self_pairs_ = 0;
  SelfScratch self_{};  // the link bounds for Self() and one pass's posed centres
  UtilitySet utilities_{};
};

}  // namespace core
