#include "core/clearance/evaluator.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {

void ClearanceEvaluator::Bind(const VoxelMapView& map, const ManipulatorModel& model, ClearancePath path) {
  map_ = map;
  coarse_map_ = map.CoarseOnly();
  model_ = model;
  path_ = path;
  if (path == ClearancePath::kExact) {
    clusters_.link_count = 0;  // covers no link
  } else {
    BuildClusterBounds(model_, clusters_);
  }
  BuildSelfBounds(model_, clusters_, self_);
  memo_.Clear();
}

std::int32_t ClearanceEvaluator::Link(std::uint32_t l, const PoseUm& pose, std::int32_t exact_below_um,
                                      WorkCounter& work) {
  if (l >= model_.LinkCount()) return fx::kInt32Max;  // no spheres to read
  const LinkModel& link = model_.links[l];
  switch (path_) {
    case ClearancePath::kExact: return EvaluateLinkClearance(LinkMap(l), link, pose, work);
    case ClearancePath::kCulled:
      return EvaluateLinkClearanceCulled(LinkMap(l), link, clusters_, l, pose, exact_below_um, work);
    case ClearancePath::kCulledMemo: break;
  }
  LinkClearanceMemo::Entry& e = memo_.link[l];
  if (e.Holds(pose, exact_below_um)) return e.value_um;
  e.value_um = EvaluateLinkClearanceCulled(LinkMap(l), link, clusters_, l, pose, exact_below_um, work);
  e.valid = !work.stopped;  // a link the budget stopped is partial: never remembered
  if (work.stopped) return e.value_um;
  e.pose = pose;
  e.exact_below_um = exact_below_um;
  e.valid = true;
  return e.value_um;
}

std::int32_t ClearanceEvaluator::Link(std::uint32_t l, const PoseUm& pose, std::int32_t exact_below_um,
                                      WorkCounter& work, SphereMarks& marks) {
  if (l >= model_.LinkCount()) return fx::kInt32Max;
  const LinkModel& link = model_.links[l];
  if (path_ == ClearancePath::kExact) return EvaluateLinkClearance(LinkMap(l), link, pose, work, marks);
  return EvaluateLinkClearanceCulled(LinkMap(l), link, clusters_, l, pose, exact_below_um, work, marks);
}

void ClearanceEvaluator::Manipulator(const PoseUm* poses, std::int32_t exact_below_um, ClearanceReport& out,
                                     WorkCounter& work) {
  out.manipulator_um = fx::kInt32Max;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) out.link_um[l] = fx::kInt32Max;
  for (std::uint32_t l = 0; l < model_.LinkCount(); ++l) {
    if (work.StopHere()) return;  // partial: the caller decides nothing on it
    const std::int32_t link_min = Link(l, poses[l], exact_below_um, work);
    out.link_um[l] = link_min;
    out.manipulator_um = fx::Min(out.manipulator_um, link_min);
  }
  if (work.stopped) return;  // the self pass belongs to the pass: not cut off once the links are whole
  const SelfClearance self = Self(poses, exact_below_um, work);
  out.self_um = self.min_um;
  out.self_pair = self.pair;
  FoldUtilities(poses, exact_below_um, out, work);
}

bool ClearanceEvaluator::AddUtility(const CapsuleUm& capsule) {
  if (utilities_.count >= kMaxUtilityCapsules) return false;
  if (!PrepareCapsule(capsule, utilities_.capsule[utilities_.count])) return false;
  ++utilities_.count;
  return true;
}

void ClearanceEvaluator::FoldUtilities(const PoseUm* poses, std::int32_t exact_below_um, ClearanceReport& out,
                                       WorkCounter& work) {
  out.utility_capsule = kNoUtility;
  out.utility_um = fx::kInt32Max;
  if (utilities_.count == 0) return;  // nothing to fold: the passes without pipes pay nothing more
  const UtilityClearance u = EvaluateUtilityClearance(model_, clusters_, self_, utilities_, poses, exact_below_um,
                                                      path_ == ClearancePath::kExact, work);
  out.utility_um = u.min_um;
  out.utility_capsule = u.capsule;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) {
    out.link_um[l] = fx::Min(out.link_um[l], u.link_um[l]);
    out.manipulator_um = fx::Min(out.manipulator_um, u.link_um[l]);
  }
}

SelfClearance ClearanceEvaluator::Self(const PoseUm* poses, std::int32_t exact_below_um, WorkCounter& work) {
  return EvaluateSelfClearance(model_, clusters_, self_, self_pairs_, poses, exact_below_um,
                               path_ == ClearancePath::kExact, work);
}

Status ClearanceEvaluator::LocateContacts(std::uint32_t l, const PoseUm& pose, const std::uint32_t* bits,
                                          VoxelIndex* out, std::uint32_t capacity, std::uint32_t& located) const {
  located = 0;
  if (l >= model_.LinkCount()) return Status::kFailedPrecondition;
  return LocateMarkedSpheres(map_, model_.links[l], pose, bits, out, capacity, located);
}

}  // namespace core
