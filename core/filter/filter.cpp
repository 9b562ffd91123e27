#include "core/filter/filter.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {
namespace {

// f_r at the candidate, marking the commanded link's spheres below k: with
// threshold k, the same decisions and contact bits on every path of the
// evaluator (core/clearance/cluster_bounds.hpp).
void EvaluateWithContacts(ClearanceEvaluator& clearance, const PoseUm* poses, const FilterSettings& settings,
                          ClearanceReport& out, FilterWorkspace& ws, std::uint32_t& contacts, WorkCounter& work) {
  out.manipulator_um = fx::kInt32Max;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) out.link_um[l] = fx::kInt32Max;
  for (auto& word : ws.contact_bits) word = 0;
  SphereMarks marks{settings.k_um, ws.contact_bits, 0};
  for (std::uint32_t l = 0; l < clearance.model().LinkCount(); ++l) {
    const std::int32_t threshold = PassThresholdUm(settings);
    const std::int32_t link_min = l == settings.commanded_link ? clearance.Link(l, poses[l], threshold, work, marks)
                                                               : clearance.Link(l, poses[l], threshold, work);
    out.link_um[l] = link_min;
    out.manipulator_um = fx::Min(out.manipulator_um, link_min);
  }
  contacts = marks.count;
  const SelfClearance self = clearance.Self(poses, settings.k_um, work);
  out.self_um = self.min_um;
  out.self_pair = self.pair;
}

// Our acceptance rule, for one clearance: clear of k, or (back-out) not
// making things worse.
bool AcceptableValue(std::int32_t candidate_um, std::int32_t current_um, std::int32_t k_um) {
  if (candidate_um >= k_um) return true;
  return current_um < k_um && candidate_um >= current_um;
}

// Self-contact (the configured link pairs) on its own: its rule is sticky.
bool SelfAcceptable(const ClearanceReport& candidate, const ClearanceReport& current, std::int32_t k_um) {
  return AcceptableValue(candidate.self_um, current.self_um, k_um);
}

// The rule for the obstacles and for self-contact alike: every candidate,
// the slides' re-checks included, passes both.
bool Acceptable(const ClearanceReport& candidate, const ClearanceReport& current, std::int32_t k_um) {
  return AcceptableValue(candidate.manipulator_um, current.manipulator_um, k_um) &&
         SelfAcceptable(candidate, current, k_um);
}

// The model against the compile-time capacities. The total is summed in 64
// bits: ManipulatorModel::TotalSpheres() is uint32 and per-link counts near
// 2^32 wrap it to a small number, which would pass a plain check and then
// overrun FilterWorkspace::contact_bits.
bool ModelFits(const ManipulatorModel& model, std::uint32_t commanded_link) {
  if (model.link_count > kMaxLinks || commanded_link >= model.link_count) return false;
  std::uint64_t total = 0;
  for (std::uint32_t l = 0; l < model.link_count; ++l) total += model.links[l].sphere_count;
  return total <= kMaxSpheres;
}

FilterResult Slid(FilterResult r, const Vec3Um& command_um, FilterOutcome outcome) {
  r.command_um = command_um;
  r.rotation_passed = false;
  r.outcome = outcome;
  return r;
}

FilterResult Zero(FilterResult r, FilterOutcome outcome) {
  r.command_um = {0, 0, 0};
  r.rotation_passed = false;
  r.outcome = outcome;
  r.accepted = r.current;
  return r;
}

}  // namespace

const char* FilterOutcomeName(FilterOutcome outcome) {
  switch (outcome) {
    case FilterOutcome::kFree: return "free";
    case FilterOutcome::kBackOut: return "back_out";
    case FilterOutcome::kStuck: return "stuck";
    case FilterOutcome::kSlid: return "slid";
    case FilterOutcome::kSlipBlocked: return "slip_blocked";
    case FilterOutcome::kRecheckFailed: return "recheck_failed";
    case FilterOutcome::kUnreachable: return "unreachable";
    case FilterOutcome::kSlidTangent: return "slid_tangent";
    case FilterOutcome::kClimbed: return "climbed";
  }
  return "unknown";
}

namespace {

// Re-checks the whole manipulator at `slid`, attitude held: safety never
// rests on the voxel prediction alone. kSlid when acceptable, with its
// report in *accepted.
FilterOutcome Recheck(ClearanceEvaluator& clearance, const Vec3Um& slid, const ClearanceReport& current,
                      const FilterSettings& settings, const PoseProvider& poses_for, FilterWorkspace& ws,
                      ClearanceReport& accepted, WorkCounter& work) {
  if (!poses_for(slid, false, ws.candidate)) return FilterOutcome::kUnreachable;
  ClearanceReport recheck{};
  clearance.Manipulator(ws.candidate, PassThresholdUm(settings), recheck, work);
  if (!Acceptable(recheck, current, settings.k_um)) return FilterOutcome::kRecheckFailed;
  accepted = recheck;
  return FilterOutcome::kSlid;
}

struct Candidate {
  Vec3Um command_um;
  FilterOutcome outcome;
};

// Re-checks candidates[0 .. count) in order, skipping zero commands and
// repeats of an earlier one. On the first that passes, fills r and returns
// true; otherwise `failure` is the last re-check's outcome.
bool TryCandidates(ClearanceEvaluator& clearance, const Candidate* candidates, std::uint32_t count, FilterResult& r,
                   const FilterSettings& settings, const PoseProvider& poses_for, FilterWorkspace& ws,
                   WorkCounter& work, std::uint32_t& passes, FilterOutcome& failure) {
  for (std::uint32_t c = 0; c < count && c < 3; ++c) {
    const Vec3Um& next = candidates[c].command_um;
    bool repeat = false;
    for (std::uint32_t e = 0; e < c; ++e) repeat = repeat || candidates[e].command_um == next;
    if (IsZero(next) || repeat) continue;
    failure = Recheck(clearance, next, r.current, settings, poses_for, ws, r.accepted, work);
    ++passes;
    if (failure == FilterOutcome::kSlid) {
      r = Slid(r, next, candidates[c].outcome);
      return true;
    }
  }
  return false;
}

// How many commanded (non-zero) components the mask removed.
std::uint32_t RemovedComponents(const Vec3Um& command, const Vec3Um& masked) {
  return std::uint32_t{command.x != 0 && masked.x == 0} + std::uint32_t{command.y != 0 && masked.y == 0} +
         std::uint32_t{command.z != 0 && masked.z == 0};
}

// Λ over the commanded link's spheres in contact (method §3.2: the minimum
// of each λ), from their voxels at X_m.
LambdaMask ContactLambda(const VoxelMapView& map, const VoxelIndex* voxels, std::uint32_t count,
                         const Vec3Um& command_um, WorkCounter& work) {
  LambdaMask lambda{};
  for (std::uint32_t c = 0; c < count; ++c) lambda = And(lambda, SlipperyMask(map, voxels[c], command_um, work));
  return lambda;
}

// The outward surface normal for the tangent rule: the normalised sum of the
// code gradients at the contact spheres' voxels. False when they are flat or
// cancel.
bool ContactNormal(const VoxelMapView& map, const VoxelIndex* voxels, std::uint32_t count, DirectionQ14& normal,
                   WorkCounter& work) {
  GradientSum sum;
  for (std::uint32_t c = 0; c < count; ++c) sum.Add(CodeGradient(map, voxels[c], work));
  return sum.Direction(normal);
}

// Slippery (method §3.2), once the command collided with the commanded
// link in contact: Λ over the contact spheres, then the candidates in the
// slide rule's order, each re-checked. True when one passed (r filled);
// false with `failure` saying why none did.
bool SlideAlongContact(ClearanceEvaluator& clearance, const PoseUm* current, const Vec3Um& command_um,
                       const FilterSettings& settings, const PoseProvider& poses_for, FilterWorkspace& ws,
                       FilterResult& r, WorkCounter& work, std::uint32_t& passes, FilterOutcome& failure) {
  const VoxelMapView& map = clearance.map();
  // Slippery (method §3.2): Λ is the minimum over the spheres in contact,
  // each judged from the voxel at its centre at X_m.
  std::uint32_t located = 0;
  const bool inside = clearance.LocateContacts(settings.commanded_link, current[settings.commanded_link],
                                               ws.contact_bits, ws.contact_voxels, kMaxSpheres, located) == Status::kOk;
  LambdaMask lambda = ContactLambda(map, ws.contact_voxels, located, command_um, work);
  if (!inside) lambda = {false, false, false};  // a sphere outside the map: no safe direction
  r.lambda = lambda;
  const Vec3Um masked = ApplyMask(lambda, command_um);

  // The candidates, each re-checked over the whole manipulator in turn; the
  // first that passes is taken (at most 3 re-checks). The paper's rule has Λ
  // alone. The tangent rule (docs/slides.md) tries Λ first where it removed
  // at most one commanded component, as on a floor or a wall, and reads no
  // normals unless Λ fails there. Otherwise it compares what Λ and the
  // tangent keep of the command: the larger first, and after a failed
  // tangent the step out before Λ, since a tangent that fails on a slope has
  // met the map's voxel steps, which stepping out crosses.
  Candidate candidates[3] = {{masked, FilterOutcome::kSlid}, {}, {}};
  std::uint32_t count = 1;
  failure = FilterOutcome::kSlipBlocked;
  const bool tangent_rule = settings.slide == SlideRule::kMaskThenTangent && inside;
  const bool mask_first = !IsZero(masked) && RemovedComponents(command_um, masked) <= 1;
  if (!tangent_rule || mask_first) {
    if (TryCandidates(clearance, candidates, 1, r, settings, poses_for, ws, work, passes, failure)) return true;
    if (!tangent_rule) return false;
  }
  DirectionQ14 normal{};
  if (!ContactNormal(map, ws.contact_voxels, located, normal, work)) return false;
  std::uint64_t kept_um2 = 0;
  const Candidate slide{TangentSlide(command_um, normal, &kept_um2), FilterOutcome::kSlidTangent};
  const Candidate climb{Climb(command_um, normal), FilterOutcome::kClimbed};
  if (mask_first) {  // Λ was tried
    candidates[0] = slide;
    candidates[1] = climb;
    count = 2;
  } else if (kept_um2 > NormSquaredUm2(masked)) {
    candidates[0] = slide;
    candidates[1] = climb;
    candidates[2] = {masked, FilterOutcome::kSlid};
    count = 3;
  } else {
    candidates[1] = slide;
    candidates[2] = climb;
    count = 3;
  }
  if (TryCandidates(clearance, candidates, count, r, settings, poses_for, ws, work, passes, failure)) return true;
  return false;
}

// Both public forms: `known` is f_r at `current` when the caller has it.
FilterResult Filter(ClearanceEvaluator& clearance, const PoseUm* current, const ClearanceReport* known,
                    const Vec3Um& command_um, const FilterSettings& settings, const PoseProvider& poses_for,
                    FilterWorkspace& ws) {
  const ManipulatorModel& model = clearance.model();
  WorkCounter work;
  FilterResult r{};
  r.lambda = LambdaMask{};

  std::uint32_t passes = 0;
  auto finish = [&](FilterResult res) {
    res.voxel_reads = work.voxel_reads;
    res.clearance_passes = passes;
    return res;
  };

  // Checked before anything is read, so a malformed model costs no work and
  // cannot overrun the workspace; its clearance is unknown.
  if (!ModelFits(model, settings.commanded_link)) {
    r.current.manipulator_um = kOutsideMapClearanceUm;
    for (auto& c : r.current.link_um) c = kOutsideMapClearanceUm;
    r.current.self_um = kOutsideMapClearanceUm;
    r.current.self_pair = kNoSelfPair;
    return finish(Zero(r, FilterOutcome::kUnreachable));
  }
  if (known != nullptr) {
    r.current = *known;
  } else {
    // With T >= k too: the decisions below only compare values < k.
    clearance.Manipulator(current, PassThresholdUm(settings), r.current, work);
    ++passes;
  }
  if (!poses_for(command_um, true, ws.candidate)) return finish(Zero(r, FilterOutcome::kUnreachable));

  ClearanceReport candidate{};
  EvaluateWithContacts(clearance, ws.candidate, settings, candidate, ws, r.contact_spheres, work);
  ++passes;
  if (Acceptable(candidate, r.current, settings.k_um)) {
    r.command_um = command_um;
    r.rotation_passed = true;
    const bool clear = candidate.manipulator_um >= settings.k_um && candidate.self_um >= settings.k_um;
    r.outcome = clear ? FilterOutcome::kFree : FilterOutcome::kBackOut;
    r.accepted = candidate;
    return finish(r);
  }

  const LinkModel& moving = model.links[settings.commanded_link];
  // Sticky (method §3.1): the commanded link is sticky, or what collides is
  // another (sticky) link, so there is nothing to slide along.
  // Self-contact is sticky whatever the links' modes: there is no slide along
  // the machine's own body.
  if (moving.mode == LinkMode::kSticky || r.contact_spheres == 0 ||
      !SelfAcceptable(candidate, r.current, settings.k_um)) {
    return finish(Zero(r, FilterOutcome::kStuck));
  }

  FilterOutcome failure = FilterOutcome::kSlipBlocked;
  if (SlideAlongContact(clearance, current, command_um, settings, poses_for, ws, r, work, passes, failure)) {
    return finish(r);
  }
  return finish(Zero(r, failure));
}

}  // namespace

FilterResult FilterCommand(ClearanceEvaluator& clearance, const PoseUm* current, const Vec3Um& command_um,
                           const FilterSettings& settings, const PoseProvider& poses_for, FilterWorkspace& workspace) {
  return Filter(clearance, current, nullptr, command_um, settings, poses_for, workspace);
}

FilterResult FilterCommand(ClearanceEvaluator& clearance, const PoseUm* current, const ClearanceReport& current_report,
                           const Vec3Um& command_um, const FilterSettings& settings, const PoseProvider& poses_for,
                           FilterWorkspace& workspace) {
  return Filter(clearance, current, &current_report, command_um, settings, poses_for, workspace);
}

bool TranslateOneLink::operator()(const Vec3Um& translation_um, bool /*with_rotation*/, PoseUm* out) const {
  if (link >= link_count || link >= kMaxLinks) return false;  // no such link: unrealisable
  for (std::uint32_t l = 0; l < link_count && l < kMaxLinks; ++l) out[l] = current[l];
  out[link].translation_um = Add(current[link].translation_um, translation_um);
  return true;
}

}  // namespace core
