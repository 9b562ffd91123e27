// The RTCA filter between the operator and the machine (method §3):
// sticky (§3.1) with our back-out rule, and slippery (§3.2) with a re-check
// of the whole manipulator that falls back to zero motion.
#pragma once

#include <cstdint>

#include "core/clearance/clearance.hpp"
#include "core/clearance/evaluator.hpp"
#include "core/filter/contact_voxels.hpp"
#include "core/filter/slippery_mask.hpp"
#include "core/filter/tangent_slide.hpp"
#include "core/fixed/rotation.hpp"
#include "core/map/voxel_map.hpp"
#include "core/model/sphere_model.hpp"

namespace core {

enum class FilterOutcome : std::uint8_t {
  kFree = 0,       // no impending collision: passed unaltered
  kBackOut,        // already below k, and the command does not reduce f_r: passed
  kStuck,          // sticky: zero motion
  kSlid,           // slippery: some components removed, re-check passed
  kSlipBlocked,    // slippery: every commanded component points into the obstacle
  kRecheckFailed,  // slippery: Λ·ΔX still collides somewhere; zero motion
  kUnreachable,    // the motion model could not realise the command; zero motion
  kSlidTangent,    // slippery, our extension: slid along the surface normal's tangent plane
  kClimbed,        // slippery, our extension: no slide passed; stepped out along the normal
  kDeferred,       // the cycle's work budget ran out before a decision: zero motion; the next
                   // cycle continues the same decision (FilterProgress)
};

const char* FilterOutcomeName(FilterOutcome outcome);

// The outcomes that slide: slippery contact with a command that moves.
constexpr bool IsSlide(FilterOutcome o) {
  return o == FilterOutcome::kSlid || o == FilterOutcome::kSlidTangent || o == FilterOutcome::kClimbed;
}

// The outcomes whose command the machine executes.
constexpr bool Moves(FilterOutcome o) {
  return o == FilterOutcome::kFree || o == FilterOutcome::kBackOut || IsSlide(o);
}

// What a candidate does with the commanded link's attitude.
enum class Attitude : std::uint8_t {
  kHeld = 0,       // kept: method §4, in slippery contact only translations pass
  kCommanded,      // the command's own rotation (the curl, about the bucket's pin)
  kCurledAtTeeth,  // the commanded curl, with the teeth moved by the translation
                   // alone: the arm compensates the swing the curl gives them
};

// Maps a Cartesian translation of the commanded link and an Attitude to the
// poses of every link. Returns false if the motion cannot be realised (for
// example, joint limits).
// A non-owning callable reference: no heap, no virtual call.
class PoseProvider {
 public:
  template <typename F>
  explicit PoseProvider(F& f)
      : context_(&f),
        call_([](void* c, const Vec3Um& t, Attitude a, PoseUm* out) { return (*static_cast<F*>(c))(t, a, out); }) {}

  bool operator()(const Vec3Um& translation_um, Attitude attitude, PoseUm* out_poses) const {
    return call_(context_, translation_um, attitude, out_poses);
  }

 private:
  void* context_;
  bool (*call_)(void*, const Vec3Um&, Attitude, PoseUm*);
};

// How a slippery link slides when its command would collide.
enum class SlideRule : std::uint8_t {
  kPaperMask = 0,        // method §3.2 only: Λ, else zero motion
  kMaskThenTangent = 1,  // Λ; where it gives nothing or fails the re-check, the
                         // tangent slide (core/filter/tangent_slide.hpp); else zero
};

struct FilterSettings {
  std::int32_t k_um;             // minimum allowable clearance
  std::uint32_t commanded_link;  // the link the translation command moves
  SlideRule slide = SlideRule::kPaperMask;
  // Every pass is exact below max(k, this) (a culled evaluator's threshold):
  // decisions compare with k only, so they are the same for any value; the
  // reports are exact further up (the warning zones' k + w). 0: k.
  std::int32_t exact_below_um = 0;
  // The call's work budget in work units (core/cycle/work_budget.hpp): once
  // its work reaches this, it stops at the next cluster, contact sphere or
  // pose and defers. f_r at X_m, when the call computes it, always completes.
  std::uint64_t work_limit = ~std::uint64_t{0};
  // Curl in slippery contact: the command has a curl, and a slide may keep
  // it (the best candidate is tried curled at the teeth, then the curl in
  // place, then the candidates with the attitude held).
  bool curl_in_contact = false;
};

// The threshold of the filter's passes.
constexpr std::int32_t PassThresholdUm(const FilterSettings& s) {
  return s.exact_below_um > s.k_um ? s.exact_below_um : s.k_um;
}

struct FilterResult {
  Vec3Um command_um;     // ΔX: the filtered translation
  bool rotation_passed;  // false when the command's rotation was removed or zeroed
  FilterOutcome outcome;
  LambdaMask lambda;              // Λ of the slippery step (all ones otherwise)
  ClearanceReport current;        // at X_m
  ClearanceReport accepted;       // at X_m + ΔX (equals current when ΔX = 0)
  std::uint32_t contact_spheres;  // commanded-link spheres below k at X_m + ΔX_I
  std::uint32_t voxel_reads;
  std::uint64_t work_units;        // the work the call did, in the cycle budget's units (WorkCounter::Units)
  std::uint32_t clearance_passes;  // whole-manipulator passes run: X_m (unless known), the candidate, re-checks
};

// The most re-checks one decision runs: Λ's under the paper's rule; under the
// tangent rule four (Λ or the tangent list's mask, the tangent, the step out,
// the rise); two more, curled, with curl in contact.
constexpr std::uint32_t MaxRechecksPerFilter(SlideRule slide, bool curl_in_contact) {
  return (slide == SlideRule::kPaperMask ? 1u : 4u) + (curl_in_contact ? 2u : 0u);
}

// Documented worst case of voxel reads in one call: the current
// configuration, the commanded one and the re-check read every sphere once;
// the Λ step reads at most 8 voxels per sphere of the commanded link. The
// tangent rule adds three more re-checks (tangent, step out, rise) and 6
// reads per commanded-link sphere.
// Curl in contact re-checks two more candidates, curled.
constexpr std::uint32_t MaxVoxelReadsPerFilter(std::uint32_t total_spheres, std::uint32_t commanded_link_spheres,
                                               SlideRule slide = SlideRule::kPaperMask, bool curl_in_contact = false) {
  const std::uint32_t rechecks = MaxRechecksPerFilter(slide, curl_in_contact);
  const std::uint32_t normals = slide == SlideRule::kPaperMask ? 0 : kMaxReadsPerCodeGradient;
  return (2 + rechecks) * total_spheres + (kMaxReadsPerSlipperyMask + normals) * commanded_link_spheres;
}

// The most candidates one list holds: four, and two curled ones when the
// command curls in contact (FilterSettings::curl_in_contact).
inline constexpr std::uint32_t kMaxSlideCandidates = 6;

// One candidate of the slippery rule and the outcome it gives when its
// re-check passes.
struct SlideCandidate {
  Vec3Um command_um;
  FilterOutcome outcome;
  Attitude attitude = Attitude::kHeld;  // kCurledAtTeeth: the command's curl kept
};

// Where a deferred decision stopped, and what it had computed: the next call
// with the same current poses, command and settings continues from here
// instead of starting again, so each call completes at least one step (a
// pass, Λ, the normals or one re-check) within a budget that fits the
// largest of them (MinCycleWorkBudget). Every result kept is a pure function
// of those inputs and the map, so the decision is the one an unbudgeted call
// makes. kStart: nothing kept.
enum class FilterStage : std::uint8_t {
  kStart = 0,
  kCandidateDone,  // `candidate` and `contact_spheres`: the pass at X_m + ΔX_I
  kLambdaDone,     // and Λ, the located contact voxels (in FilterWorkspace) and the candidate list
};

struct FilterProgress {
  FilterStage stage = FilterStage::kStart;
  ClearanceReport candidate{};
  std::uint32_t contact_spheres = 0;
  LambdaMask lambda{};
  std::uint32_t located = 0;                            // FilterWorkspace::contact_voxels[0 .. located)
  bool inside = false;                                  // every contact sphere inside the map
  bool after_normal = false;                            // the list is the tangent rule's, built from the normal
  bool curls_added = false;                             // curl in contact: the curled candidates were listed once
  SlideCandidate list[kMaxSlideCandidates] = {};        // one list: the first, or the tangent rule's
  std::uint32_t count = 0;                              // list[0 .. count)
  std::uint32_t next = 0;                               // the first candidate not yet re-checked
  FilterOutcome failure = FilterOutcome::kSlipBlocked;  // the last re-check's outcome
};

// Scratch memory for one call, owned by the caller (statically, on the target).
struct FilterWorkspace {
  PoseUm candidate[kMaxLinks];
  std::uint32_t contact_bits[kMaxSpheres / 32];
  VoxelIndex contact_voxels[kMaxSpheres];  // at X_m, located once for Λ and the normals
  ContactRepeats contact_repeats;          // which of them share a voxel
};

// Filters one translation command on the map and the model `clearance` is
// bound to. `current` holds the poses at X_m. Every pass runs with threshold
// k: on a culled evaluator (core/clearance/evaluator.hpp) every decision and
// contact bit is the exact path's (on refined maps), link values >= k are
// lower bounds, and each culled pass may read up to ClusterCount(model)
// voxels more than its spheres; through its memo, links whose pose did not
// change are not read again. Every loop is bounded by the model's sphere
// counts (<= kMaxSpheres) and links.
FilterResult FilterCommand(ClearanceEvaluator& clearance, const PoseUm* current, const Vec3Um& command_um,
                           const FilterSettings& settings, const PoseProvider& poses_for, FilterWorkspace& workspace);

// The same, with f_r at `current` already known (for example the previous
// cycle's accepted report, computed at exactly these poses): one voxel read
// per sphere fewer. `current_report` must be what clearance.Manipulator
// would return for `current` with threshold k.
FilterResult FilterCommand(ClearanceEvaluator& clearance, const PoseUm* current, const ClearanceReport& current_report,
                           const Vec3Um& command_um, const FilterSettings& settings, const PoseProvider& poses_for,
                           FilterWorkspace& workspace);

// The budgeted form (settings.work_limit): `current_report` as above, or
// null to compute it. A kDeferred result leaves in `progress` (and in
// `workspace`) what the next call needs to continue; any other result resets
// it. The caller passes the same poses, command and settings to continue,
// and resets `progress` when any of them changes.
FilterResult FilterCommand(ClearanceEvaluator& clearance, const PoseUm* current, const ClearanceReport* current_report,
                           const Vec3Um& command_um, const FilterSettings& settings, const PoseProvider& poses_for,
                           FilterWorkspace& workspace, FilterProgress& progress);

// A pose provider for the simplest motion: one rigid link translates, the
// rest stay. Used by tests and by tools that probe a single link.
struct TranslateOneLink {
  const PoseUm* current;
  std::uint32_t link_count;
  std::uint32_t link;

  // Out of line: inlined into a caller with a short pose array, GCC's
  // -Warray-bounds (release builds) cannot see that link_count bounds the copy.
  bool operator()(const Vec3Um& translation_um, Attitude attitude, PoseUm* out) const;
};

}  // namespace core
