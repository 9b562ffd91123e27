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
    if (work.StopHere()) return;  // partial: the caller defers
    const std::int32_t threshold = PassThresholdUm(settings);
    const std::int32_t link_min = l == settings.commanded_link ? clearance.Link(l, poses[l], threshold, work, marks)
                                                               : clearance.Link(l, poses[l], threshold, work);
    out.link_um[l] = link_min;
    out.manipulator_um = fx::Min(out.manipulator_um, link_min);
  }
  contacts = marks.count;
  if (work.stopped) return;
  const SelfClearance self = clearance.Self(poses, settings.k_um, work);
  out.self_um = self.min_um;
  out.self_pair = self.pair;
  clearance.FoldUtilities(poses, PassThresholdUm(settings), out, work);
}

// Our acceptance rule, for one clearance: clear of k, or (back-out) not
// making things worse.
bool AcceptableValue(std::int32_t candidate_um, std::int32_t current_um, std::int32_t k_um) {
  if (candidate_um >= k_um) return true;
  return current_um < k_um && candidate_um >= current_um;
}

// Self-contact (the configured link pairs) and the utilities, each on its
// own: their rule is sticky for every link.
bool StickyAcceptable(const ClearanceReport& candidate, const ClearanceReport& current, std::int32_t k_um) {
  return AcceptableValue(candidate.self_um, current.self_um, k_um) &&
         AcceptableValue(candidate.utility_um, current.utility_um, k_um);
}

// The rule for the obstacles, self-contact and the utilities alike: every
// candidate, the slides' re-checks included, passes them all.
bool Acceptable(const ClearanceReport& candidate, const ClearanceReport& current, std::int32_t k_um) {
  return AcceptableValue(candidate.manipulator_um, current.manipulator_um, k_um) &&
         StickyAcceptable(candidate, current, k_um);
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

FilterResult Slid(FilterResult r, const Vec3Um& command_um, FilterOutcome outcome, bool rotation_passed) {
  r.command_um = command_um;
  r.rotation_passed = rotation_passed;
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
    case FilterOutcome::kDeferred: return "deferred";
  }
  return "unknown";
}

namespace {

// Re-checks the whole manipulator at the candidate: safety never rests on
// the voxel prediction alone. kSlid when acceptable, with its report in
// *accepted; kDeferred when the budget stopped the pass.
FilterOutcome Recheck(ClearanceEvaluator& clearance, const SlideCandidate& slid, const ClearanceReport& current,
                      const FilterSettings& settings, const PoseProvider& poses_for, FilterWorkspace& ws,
                      ClearanceReport& accepted, WorkCounter& work) {
  if (work.StopHere(kWorkPerPose)) return FilterOutcome::kDeferred;
  ++work.poses;
  if (!poses_for(slid.command_um, slid.attitude, ws.candidate)) return FilterOutcome::kUnreachable;
  ClearanceReport recheck{};
  clearance.Manipulator(ws.candidate, PassThresholdUm(settings), recheck, work);
  if (work.stopped) return FilterOutcome::kDeferred;
  if (!Acceptable(recheck, current, settings.k_um)) return FilterOutcome::kRecheckFailed;
  accepted = recheck;
  return FilterOutcome::kSlid;
}

enum class ListResult : std::uint8_t { kPassed, kExhausted, kDeferred };

// Re-checks p.list[p.next .. p.count) in order, skipping held candidates that
// do not move and repeats of an earlier one. On the first that passes fills r; when the
// budget stops a re-check, p.next stays at it, to be re-checked first in
// the next call; otherwise p.failure is the last re-check's outcome.
ListResult TryList(ClearanceEvaluator& clearance, FilterProgress& p, FilterResult& r, const FilterSettings& settings,
                   const PoseProvider& poses_for, FilterWorkspace& ws, WorkCounter& work, std::uint32_t& passes) {
  for (; p.next < p.count && p.next < kMaxSlideCandidates; ++p.next) {
    const SlideCandidate& next = p.list[p.next];
    bool repeat = false;
    for (std::uint32_t e = 0; e < p.next; ++e) {
      repeat = repeat || (p.list[e].command_um == next.command_um && p.list[e].attitude == next.attitude);
    }
    // A held candidate that does not move does nothing; a curled one still turns the bucket.
    if ((IsZero(next.command_um) && next.attitude == Attitude::kHeld) || repeat) continue;
    const FilterOutcome outcome = Recheck(clearance, next, r.current, settings, poses_for, ws, r.accepted, work);
    ++passes;
    if (outcome == FilterOutcome::kDeferred) return ListResult::kDeferred;
    p.failure = outcome;
    if (outcome == FilterOutcome::kSlid) {
      r = Slid(r, next.command_um, next.outcome, next.attitude != Attitude::kHeld);
      return ListResult::kPassed;
    }
  }
  return ListResult::kExhausted;
}

// How many commanded (non-zero) components the mask removed.
std::uint32_t RemovedComponents(const Vec3Um& command, const Vec3Um& masked) {
  return std::uint32_t{command.x != 0 && masked.x == 0} + std::uint32_t{command.y != 0 && masked.y == 0} +
         std::uint32_t{command.z != 0 && masked.z == 0};
}

// The tangent rule tries Λ first where it removed at most one commanded
// component, as on a floor or a wall, and reads no normals unless Λ fails.
bool MaskFirst(const Vec3Um& command_um, const Vec3Um& masked) {
  return !IsZero(masked) && RemovedComponents(command_um, masked) <= 1;
}

// Curl in contact, once per decision (the first list that has candidates):
// its first candidate is tried with the command's curl, the teeth held on the
// slid path, then the curl in place (the translation removed: a bucket wedged
// at the end of a pass can still turn), and then the list with the attitude
// held (the curl alone removed), in its order.
void AddCurls(const FilterSettings& settings, FilterProgress& p) {
  if (!settings.curl_in_contact || p.curls_added || p.count == 0 || p.count > kMaxSlideCandidates - 2) return;
  for (std::uint32_t i = p.count; i > 0; --i) p.list[i + 1] = p.list[i - 1];
  p.list[0] = p.list[2];
  p.list[0].attitude = Attitude::kCurledAtTeeth;
  p.list[1] = {{0, 0, 0}, p.list[2].outcome, Attitude::kCurledAtTeeth};
  p.count += 2;
  p.curls_added = true;
}

// Slippery (method §3.2): Λ is the minimum over the spheres in contact,
// each judged from the voxel at its centre at X_m. Then the first list: Λ
// alone under the paper's rule, and under the tangent rule where MaskFirst.
// False when the budget stopped it (p unchanged).
bool StartSlide(ClearanceEvaluator& clearance, const PoseUm* current, const Vec3Um& command_um,
                const FilterSettings& settings, FilterWorkspace& ws, FilterProgress& p, WorkCounter& work) {
  std::uint32_t located = 0;
  const bool inside = clearance.LocateContacts(settings.commanded_link, current[settings.commanded_link],
                                               ws.contact_bits, ws.contact_voxels, kMaxSpheres, located) == Status::kOk;
  FindContactRepeats(ws.contact_voxels, located, ws.contact_repeats);
  LambdaMask lambda = ContactLambda(clearance.map(), ws.contact_voxels, ws.contact_repeats, located, command_um, work);
  if (work.stopped) return false;
  if (!inside) lambda = {false, false, false};  // a sphere outside the map: no safe direction
  p.lambda = lambda;
  p.located = located;
  p.inside = inside;
  const Vec3Um masked = ApplyMask(lambda, command_um);
  const bool tangent_rule = settings.slide == SlideRule::kMaskThenTangent && inside;
  p.count = 0;
  if (!tangent_rule || MaskFirst(command_um, masked)) p.list[p.count++] = {masked, FilterOutcome::kSlid};
  AddCurls(settings, p);
  p.next = 0;
  p.after_normal = false;
  p.stage = FilterStage::kLambdaDone;
  return true;
}

// The tangent rule's list (docs/slides.md). Where Λ was tried: the tangent
// slide, then the step out along the normal. Otherwise it compares what Λ
// and the tangent keep of the command: the larger first, and after a failed
// tangent the step out before Λ, since a tangent that fails on a slope has
// met the map's voxel steps, which stepping out crosses. Last, above a
// surface that faces up, the step straight up (Rise). An empty list when
// the normals are flat. False when the budget stopped the normals (p
// unchanged).
bool BuildTangentList(const VoxelMapView& map, const Vec3Um& command_um, const FilterSettings& settings,
                      const FilterWorkspace& ws, FilterProgress& p, WorkCounter& work) {
  DirectionQ14 normal{};
  const bool have_normal = ContactNormal(map, ws.contact_voxels, ws.contact_repeats, p.located, normal, work);
  if (work.stopped) return false;
  p.after_normal = true;
  p.next = 0;
  p.count = 0;
  if (!have_normal) return true;
  const Vec3Um masked = ApplyMask(p.lambda, command_um);
  std::uint64_t kept_um2 = 0;
  const SlideCandidate slide{TangentSlide(command_um, normal, &kept_um2), FilterOutcome::kSlidTangent};
  const std::int64_t step_um = LengthUm(command_um);
  const SlideCandidate climb{Climb(step_um, normal), FilterOutcome::kClimbed};
  const SlideCandidate mask{masked, FilterOutcome::kSlid};
  if (MaskFirst(command_um, masked)) {  // Λ was tried
    p.list[0] = slide;
    p.list[1] = climb;
    p.count = 2;
  } else if (kept_um2 > NormSquaredUm2(masked)) {
    p.list[0] = slide;
    p.list[1] = climb;
    p.list[2] = mask;
    p.count = 3;
  } else {
    p.list[0] = mask;
    p.list[1] = slide;
    p.list[2] = climb;
    p.count = 3;
  }
  // Last, so that it changes nothing where an earlier candidate passes.
  if (normal.z > 0) p.list[p.count++] = {Rise(step_um), FilterOutcome::kClimbed};
  AddCurls(settings, p);
  return true;
}

// Slippery, once the command collided with the commanded link in contact,
// from wherever p stopped: Λ, then the candidates in the slide rule's order,
// each re-checked over the whole manipulator (at most 4 re-checks, 6 with
// curl in contact). The
// slide's outcome with r filled, kDeferred, or why none passed.
FilterOutcome ContinueSlide(ClearanceEvaluator& clearance, const PoseUm* current, const Vec3Um& command_um,
                            const FilterSettings& settings, const PoseProvider& poses_for, FilterWorkspace& ws,
                            FilterResult& r, FilterProgress& p, WorkCounter& work, std::uint32_t& passes) {
  if (p.stage == FilterStage::kCandidateDone && !StartSlide(clearance, current, command_um, settings, ws, p, work)) {
    return FilterOutcome::kDeferred;
  }
  r.lambda = p.lambda;
  const bool tangent_rule = settings.slide == SlideRule::kMaskThenTangent && p.inside;
  for (std::uint32_t list = 0; list < 2; ++list) {  // the first list, then the tangent rule's
    const ListResult tried = TryList(clearance, p, r, settings, poses_for, ws, work, passes);
    if (tried == ListResult::kPassed) return r.outcome;
    if (tried == ListResult::kDeferred) return FilterOutcome::kDeferred;
    if (!tangent_rule || p.after_normal) break;
    if (!BuildTangentList(clearance.map(), command_um, settings, ws, p, work)) return FilterOutcome::kDeferred;
  }
  return p.failure;
}

// The candidate X_m + ΔX_I (method §3): its pass, and the decisions it
// settles: free, back-out, sticky. kDeferred when the budget stopped it;
// kSlid (a marker, nothing executed) when the slippery rule must go on.
FilterOutcome DecideOnCandidate(ClearanceEvaluator& clearance, const Vec3Um& command_um, const FilterSettings& settings,
                                const PoseProvider& poses_for, FilterWorkspace& ws, FilterProgress& p, FilterResult& r,
                                WorkCounter& work, std::uint32_t& passes) {
  if (work.StopHere(kWorkPerPose)) return FilterOutcome::kDeferred;
  ++work.poses;
  if (!poses_for(command_um, Attitude::kCommanded, ws.candidate)) return FilterOutcome::kUnreachable;
  EvaluateWithContacts(clearance, ws.candidate, settings, p.candidate, ws, p.contact_spheres, work);
  ++passes;
  r.contact_spheres = p.contact_spheres;
  if (work.stopped) return FilterOutcome::kDeferred;
  p.stage = FilterStage::kCandidateDone;
  const ClearanceReport& candidate = p.candidate;
  if (Acceptable(candidate, r.current, settings.k_um)) {
    r.command_um = command_um;
    r.rotation_passed = true;
    const bool clear = candidate.manipulator_um >= settings.k_um && candidate.self_um >= settings.k_um &&
                       candidate.utility_um >= settings.k_um;
    r.outcome = clear ? FilterOutcome::kFree : FilterOutcome::kBackOut;
    r.accepted = candidate;
    return r.outcome;
  }
  // Sticky (method §3.1): the commanded link is sticky, or what collides is
  // another (sticky) link, so there is nothing to slide along. Self-contact
  // and the utilities are sticky whatever the links' modes: there is no
  // slide along the machine's own body, nor along a pipe.
  if (clearance.model().links[settings.commanded_link].mode == LinkMode::kSticky || p.contact_spheres == 0 ||
      !StickyAcceptable(candidate, r.current, settings.k_um)) {
    return FilterOutcome::kStuck;
  }
  return FilterOutcome::kSlid;
}

// Every public form: `known` is f_r at `current` when the caller has it.
FilterResult Filter(ClearanceEvaluator& clearance, const PoseUm* current, const ClearanceReport* known,
                    const Vec3Um& command_um, const FilterSettings& settings, const PoseProvider& poses_for,
                    FilterWorkspace& ws, FilterProgress& p) {
  WorkCounter work;
  FilterResult r{};
  r.lambda = LambdaMask{};
  std::uint32_t passes = 0;
  auto finish = [&](FilterResult res) {
    res.voxel_reads = work.voxel_reads;
    res.work_units = work.Units();
    res.clearance_passes = passes;
    if (res.outcome != FilterOutcome::kDeferred) p = FilterProgress{};
    return res;
  };

  // Checked before anything is read, so a malformed model costs no work and
  // cannot overrun the workspace; its clearance is unknown.
  if (!ModelFits(clearance.model(), settings.commanded_link)) {
    r.current.manipulator_um = kOutsideMapClearanceUm;
    for (auto& c : r.current.link_um) c = kOutsideMapClearanceUm;
    r.current.self_um = kOutsideMapClearanceUm;
    r.current.self_pair = kNoSelfPair;
    r.current.utility_um = kOutsideMapClearanceUm;
    r.current.utility_capsule = kNoUtility;
    return finish(Zero(r, FilterOutcome::kUnreachable));
  }
  if (known != nullptr) {
    r.current = *known;
  } else {
    // With T >= k too: the decisions below only compare values < k. Always
    // whole: a deferral keeps it as the setpoint's clearance.
    clearance.Manipulator(current, PassThresholdUm(settings), r.current, work);
    ++passes;
  }
  work.work_limit = settings.work_limit;
  if (p.stage == FilterStage::kStart) {
    const FilterOutcome decided = DecideOnCandidate(clearance, command_um, settings, poses_for, ws, p, r, work, passes);
    if (decided == FilterOutcome::kFree || decided == FilterOutcome::kBackOut) return finish(r);
    if (decided != FilterOutcome::kSlid) return finish(Zero(r, decided));
  }
  // A continued call reaches here only after the candidate sent it to the
  // slippery rule.
  r.contact_spheres = p.contact_spheres;
  const FilterOutcome slide =
      ContinueSlide(clearance, current, command_um, settings, poses_for, ws, r, p, work, passes);
  return finish(IsSlide(slide) ? r : Zero(r, slide));
}

}  // namespace

FilterResult FilterCommand(ClearanceEvaluator& clearance, const PoseUm* current, const Vec3Um& command_um,
                           const FilterSettings& settings, const PoseProvider& poses_for, FilterWorkspace& workspace) {
  FilterProgress progress{};
  return Filter(clearance, current, nullptr, command_um, settings, poses_for, workspace, progress);
}

FilterResult FilterCommand(ClearanceEvaluator& clearance, const PoseUm* current, const ClearanceReport& current_report,
                           const Vec3Um& command_um, const FilterSettings& settings, const PoseProvider& poses_for,
                           FilterWorkspace& workspace) {
  FilterProgress progress{};
  return Filter(clearance, current, &current_report, command_um, settings, poses_for, workspace, progress);
}

FilterResult FilterCommand(ClearanceEvaluator& clearance, const PoseUm* current, const ClearanceReport* current_report,
                           const Vec3Um& command_um, const FilterSettings& settings, const PoseProvider& poses_for,
                           FilterWorkspace& workspace, FilterProgress& progress) {
  return Filter(clearance, current, current_report, command_um, settings, poses_for, workspace, progress);
}

bool TranslateOneLink::operator()(const Vec3Um& translation_um, Attitude /*attitude*/, PoseUm* out) const {
  if (link >= link_count || link >= kMaxLinks) return false;  // no such link: unrealisable
  for (std::uint32_t l = 0; l < link_count && l < kMaxLinks; ++l) out[l] = current[l];
  out[link].translation_um = Add(current[link].translation_um, translation_um);
  return true;
}

}  // namespace core
