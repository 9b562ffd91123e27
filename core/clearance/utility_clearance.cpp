#include "core/clearance/utility_clearance.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {
namespace {

constexpr std::int64_t kFarAxisUm = std::int64_t{1} << 30;
constexpr std::int64_t kUnitScaleQ30 = std::int64_t{1} << 30;
constexpr std::int64_t kScaledAxisMinUm = std::int64_t{1} << 28;

std::int64_t RadiusOrZero(std::int32_t r) { return r > 0 ? r : 0; }
bool WithinCoord(std::int32_t v) { return v >= -kMaxUtilityCoordUm && v <= kMaxUtilityCoordUm; }
std::int64_t Max3(std::int64_t a, std::int64_t b, std::int64_t c) { return a > b ? (a > c ? a : c) : (b > c ? b : c); }
std::int32_t Lo(std::int32_t a, std::int32_t b, std::int32_t r) { return (a < b ? a : b) - r; }
std::int32_t Hi(std::int32_t a, std::int32_t b, std::int32_t r) { return (a > b ? a : b) + r; }

// The segment point nearest p (the comment in the header has the bounds):
// false, with q untouched, when some |p_i - a_i| >= 2^30.
bool NearestPoint(const Vec3Um& p, const PreparedCapsule& c, Vec3Um& q) {
  const Vec3Um& a = c.capsule.a_um;
  const std::int64_t wx = std::int64_t{p.x} - a.x, wy = std::int64_t{p.y} - a.y, wz = std::int64_t{p.z} - a.z;
  if (Max3(fx::Abs64(wx), fx::Abs64(wy), fx::Abs64(wz)) >= kFarAxisUm) return false;
  // |w_i| < 2^30 and |u_i| <= 2^30 + 4: the sum stays below 3.1 * 2^60.
  const std::int64_t dot = wx * c.unit_q30.x + wy * c.unit_q30.y + wz * c.unit_q30.z;
  std::int64_t s = dot >> 30;  // floor
  if (s < 0) s = 0;
  if (s > c.length_um) s = c.length_um;
  // s <= L < 2^29.8: each product below 2^60.
  q = {static_cast<std::int32_t>(a.x + ((c.unit_q30.x * s) >> 30)),
       static_cast<std::int32_t>(a.y + ((c.unit_q30.y * s) >> 30)),
       static_cast<std::int32_t>(a.z + ((c.unit_q30.z * s) >> 30))};
  return true;
}

// Far from the capsule: |p - x| >= |p - a| - |b - a| >= max_i |p_i - a_i| - L - 1
// for every segment point x.
std::int32_t FarValue(const Vec3Um& p, std::int32_t radius_um, const PreparedCapsule& c) {
  const Vec3Um& a = c.capsule.a_um;
  const std::int64_t most =
      Max3(fx::Abs64(std::int64_t{p.x} - a.x), fx::Abs64(std::int64_t{p.y} - a.y), fx::Abs64(std::int64_t{p.z} - a.z));
  return fx::SaturateToInt32(most - c.length_um - 1 - RadiusOrZero(radius_um) - c.capsule.radius_um -
                             kCapsuleClosestSlackUm);
}

}  // namespace

bool CapsuleInRange(const CapsuleUm& c) {
  return WithinCoord(c.a_um.x) && WithinCoord(c.a_um.y) && WithinCoord(c.a_um.z) && WithinCoord(c.b_um.x) &&
         WithinCoord(c.b_um.y) && WithinCoord(c.b_um.z) && c.radius_um > 0 && c.radius_um <= kMaxUtilityRadiusUm;
}

bool PrepareCapsule(const CapsuleUm& c, PreparedCapsule& out) {
  if (!CapsuleInRange(c)) return false;
  const std::int64_t dx = std::int64_t{c.b_um.x} - c.a_um.x;
  const std::int64_t dy = std::int64_t{c.b_um.y} - c.a_um.y;
  const std::int64_t dz = std::int64_t{c.b_um.z} - c.a_um.z;  // each |d_i| <= 2^29
  PreparedCapsule p{};
  p.capsule = c;
  p.length_um =
      static_cast<std::int32_t>(fx::Isqrt64(static_cast<std::uint64_t>(dx * dx) + static_cast<std::uint64_t>(dy * dy) +
                                            static_cast<std::uint64_t>(dz * dz)));  // < 3 * 2^58
  const std::int64_t most = Max3(fx::Abs64(dx), fx::Abs64(dy), fx::Abs64(dz));
  if (most > 0) {
    // Scaled up until the largest axis is at least 2^28 (at most 28
    // doublings), so that the floor of the norm is within 2^-28 of it.
    std::int64_t scale = 1;
    for (int i = 0; i < 29 && most * scale < kScaledAxisMinUm; ++i) scale *= 2;
    const std::int64_t sx = dx * scale, sy = dy * scale, sz = dz * scale;  // each < 2^29
    const std::int64_t norm = fx::Isqrt64(static_cast<std::uint64_t>(sx * sx) + static_cast<std::uint64_t>(sy * sy) +
                                          static_cast<std::uint64_t>(sz * sz));
    p.unit_q30 = {static_cast<std::int32_t>(fx::DivRound(sx * kUnitScaleQ30, norm)),
                  static_cast<std::int32_t>(fx::DivRound(sy * kUnitScaleQ30, norm)),
                  static_cast<std::int32_t>(fx::DivRound(sz * kUnitScaleQ30, norm))};
  }
  const std::int32_t r = c.radius_um;
  p.box_min_um = {Lo(c.a_um.x, c.b_um.x, r), Lo(c.a_um.y, c.b_um.y, r), Lo(c.a_um.z, c.b_um.z, r)};
  p.box_max_um = {Hi(c.a_um.x, c.b_um.x, r), Hi(c.a_um.y, c.b_um.y, r), Hi(c.a_um.z, c.b_um.z, r)};
  out = p;
  return true;
}

std::int32_t SphereCapsuleClearanceUm(const Vec3Um& p, std::int32_t radius_um, const PreparedCapsule& c) {
  Vec3Um q{};
  if (!NearestPoint(p, c, q)) return FarValue(p, radius_um, c);
  return fx::SubSat(SphereSphereClearanceUm(p, radius_um, q, c.capsule.radius_um), kCapsuleClosestSlackUm);
}

namespace {

// One pass: the links against the capsules, culled with threshold T.
class UtilityPass {
 public:
  UtilityPass(const ManipulatorModel& model, const ClusterBounds& clusters, const SelfScratch& bounds,
              const PoseUm* poses, std::int32_t exact_below_um, WorkCounter& work)
      : model_(model), clusters_(clusters), bounds_(bounds), poses_(poses), t_(exact_below_um), work_(work) {}

  // Whether link l is culled (bounds built, pose within the slack), and
  // its posed bound's centre. Also grows the machine's box.
  void PoseLinks(std::uint32_t links, bool exact) {
    exact_ = exact;
    boxed_ = !exact;
    for (auto& b : best_) b = t_;
    for (std::uint32_t l = 0; l < links; ++l) {
      culled_[l] = !exact && bounds_.link_bound_ok[l] && clusters_.count[l] != 0 && PoseWithinSlack(poses_[l]);
      if (!culled_[l]) {
        boxed_ = false;
        continue;
      }
      centre_[l] = Apply(poses_[l], bounds_.link_bound[l].centre_um);
      const std::int32_t r = bounds_.link_bound[l].radius_um;  // < 2^30: the centre +- r fits int64
      Grow(box_min_, centre_[l], -r, l == 0);
      Grow(box_max_, centre_[l], r, l == 0);
    }
  }

  // The lower bound the machine's box gives for every sphere against c when
  // it proves them all at least T + margin clear; INT32_MIN otherwise.
  std::int32_t BoxValue(const PreparedCapsule& c) {
    if (!boxed_) return fx::kInt32Min;
    ++work_.capsule_box_tests;
    const std::int64_t gap = Max3(Gap(box_min_.x, box_max_.x, c.box_min_um.x, c.box_max_um.x),
                                  Gap(box_min_.y, box_max_.y, c.box_min_um.y, c.box_max_um.y),
                                  Gap(box_min_.z, box_max_.z, c.box_min_um.z, c.box_max_um.z));
    const std::int64_t value = gap - kUtilityPoseSlackUm;
    return value >= std::int64_t{t_} + kCapsuleCullMarginUm ? fx::SaturateToInt32(value) : fx::kInt32Min;
  }

  std::int32_t Link(std::uint32_t l, const PreparedCapsule& c) {
    const LinkModel& link = model_.links[l];
    if (!culled_[l]) return Members(l, 0, link.sphere_count, c);
    const std::int32_t whole = BoundValue(l, centre_[l], bounds_.link_bound[l].radius_um, c);
    if (whole != fx::kInt32Min) return whole;
    std::int32_t v = fx::kInt32Max;
    for (std::uint32_t i = 0; i < clusters_.count[l]; ++i) {  // <= kMaxClusters in all
      const SphereUm& b = clusters_.bound[clusters_.first[l] + i];
      const std::int32_t bound = BoundValue(l, Apply(poses_[l], b.centre_um), b.radius_um, c);
      if (bound != fx::kInt32Min) {
        v = fx::Min(v, bound);
        continue;
      }
      const std::uint32_t begin = i * kClusterSize;
      const std::uint32_t end = begin + kClusterSize < link.sphere_count ? begin + kClusterSize : link.sphere_count;
      v = fx::Min(v, Members(l, begin, end, c));
    }
    return v;
  }

 private:
  // What proves a bound cannot lower link l's value: T, or the least value
  // found for the link so far, plus the approximations' margin.
  std::int64_t Margin(std::uint32_t l) const { return std::int64_t{best_[l]} + kCapsuleCullMarginUm; }

  static void Grow(Vec3Um& box, const Vec3Um& centre, std::int32_t r, bool first) {
    const Vec3Um v{fx::AddSat(centre.x, r), fx::AddSat(centre.y, r), fx::AddSat(centre.z, r)};
    if (first) {
      box = v;
      return;
    }
    const bool lower = r < 0;
    box.x = lower ? fx::Min(box.x, v.x) : fx::Max(box.x, v.x);
    box.y = lower ? fx::Min(box.y, v.y) : fx::Max(box.y, v.y);
    box.z = lower ? fx::Min(box.z, v.z) : fx::Max(box.z, v.z);
  }

  // The separation of two intervals on one axis, 0 when they overlap.
  static std::int64_t Gap(std::int32_t lo_a, std::int32_t hi_a, std::int32_t lo_b, std::int32_t hi_b) {
    if (std::int64_t{lo_b} > hi_a) return std::int64_t{lo_b} - hi_a;
    if (std::int64_t{lo_a} > hi_b) return std::int64_t{lo_a} - hi_b;
    return 0;
  }

  // A bound (centre p, radius R) of link l against c, no square root: when
  // it proves every member at least Margin(l) clear, a value that cannot
  // lower the link's (the least found so far once one is below T, else at
  // least T), so that a value below T is always a member's (the exact
  // path's); INT32_MIN otherwise.
  std::int32_t BoundValue(std::uint32_t l, const Vec3Um& p, std::int32_t radius_um, const PreparedCapsule& c) {
    ++work_.capsule_tests;
    Vec3Um q{};
    const std::int64_t slack = kCapsuleClosestSlackUm + kUtilityPoseSlackUm;
    if (!NearestPoint(p, c, q)) {
      const std::int32_t far = fx::SubSat(FarValue(p, radius_um, c), kUtilityPoseSlackUm);
      return far >= Margin(l) ? far : fx::kInt32Min;
    }
    if (!SpheresApart(p, radius_um, q, c.capsule.radius_um, Margin(l) + slack)) return fx::kInt32Min;
    if (best_[l] < t_) return best_[l];
    return fx::Max(t_,
                   fx::SaturateToInt32(CoarseDistanceUm(p, q) - RadiusOrZero(radius_um) - c.capsule.radius_um - slack));
  }

  // Spheres [begin, end) of link l against c: on the culled path each one
  // that BoundValue proves cannot lower the link's value stands at its
  // value; the others are valued with their root.
  std::int32_t Members(std::uint32_t l, std::uint32_t begin, std::uint32_t end, const PreparedCapsule& c) {
    const LinkModel& link = model_.links[l];
    const PoseUm& pose = poses_[l];
    std::int32_t v = fx::kInt32Max;
    if (link.spheres == nullptr) return v;
    for (std::uint32_t m = begin; m < end; ++m) {  // <= the link's spheres
      const SphereUm& s = link.spheres[m];
      const Vec3Um p = Apply(pose, s.centre_um);
      if (!exact_) {  // a root only for a sphere that may be below T
        const std::int32_t clear = BoundValue(l, p, s.radius_um, c);
        if (clear != fx::kInt32Min) {
          v = fx::Min(v, clear);
          continue;
        }
      }
      ++work_.capsule_tests;
      ++work_.capsule_values;
      const std::int32_t value = fx::SubSat(SphereCapsuleClearanceUm(p, s.radius_um, c), kUtilityPoseSlackUm);
      v = fx::Min(v, value);
      best_[l] = fx::Min(best_[l], value);
    }
    return v;
  }

  const ManipulatorModel& model_;
  const ClusterBounds& clusters_;
  const SelfScratch& bounds_;
  const PoseUm* poses_;
  std::int32_t t_;
  WorkCounter& work_;
  bool culled_[kMaxLinks] = {};
  Vec3Um centre_[kMaxLinks] = {};
  bool exact_ = false;  // every sphere valued, nothing culled
  // Per link, the least member value found in this pass, T to start: what
  // cannot go below it is skipped, so roots are taken only for values that
  // lower a link's value.
  std::int32_t best_[kMaxLinks] = {};
  bool boxed_ = false;  // every link culled: the machine's box holds every sphere
  Vec3Um box_min_{};
  Vec3Um box_max_{};
};

}  // namespace

UtilityClearance EvaluateUtilityClearance(const ManipulatorModel& model, const ClusterBounds& clusters,
                                          const SelfScratch& bounds, const UtilitySet& set, const PoseUm* poses,
                                          std::int32_t exact_below_um, bool exact, WorkCounter& work) {
  UtilityClearance out{};
  for (auto& v : out.link_um) v = fx::kInt32Max;
  out.min_um = fx::kInt32Max;
  out.capsule = kNoUtility;
  const std::uint32_t links = model.LinkCount() < kMaxLinks ? model.LinkCount() : kMaxLinks;
  const std::uint32_t count = set.count < kMaxUtilityCapsules ? set.count : kMaxUtilityCapsules;
  if (count == 0 || links == 0) return out;
  ++work.utility_passes;
  UtilityPass pass(model, clusters, bounds, poses, exact_below_um, work);
  pass.PoseLinks(links, exact);
  for (std::uint32_t i = 0; i < count; ++i) {
    const PreparedCapsule& c = set.capsule[i];
    const std::int32_t boxed = pass.BoxValue(c);
    for (std::uint32_t l = 0; l < links; ++l) {
      const std::int32_t v = boxed != fx::kInt32Min ? boxed : pass.Link(l, c);
      out.link_um[l] = fx::Min(out.link_um[l], v);
      if (v < out.min_um) {
        out.min_um = v;
        out.capsule = static_cast<std::uint8_t>(i);
      }
    }
  }
  return out;
}

}  // namespace core
