#include "core/clearance/self_clearance.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {
namespace {

constexpr std::int64_t kExactAxisLimit = std::int64_t{1} << 31;

std::int64_t RadiusOrZero(std::int32_t r) { return r > 0 ? r : 0; }
std::int64_t AbsDiff(std::int32_t a, std::int32_t b) { return fx::Abs64(std::int64_t{a} - b); }

// A lower bound of the clearance of two posed bounds without a square root,
// for telemetry when the link bounds alone clear the pair.
std::int32_t CoarseValue(const Vec3Um& a, std::int32_t ra, const Vec3Um& b, std::int32_t rb) {
  return fx::SaturateToInt32(CoarseDistanceUm(a, b) - RadiusOrZero(ra) - RadiusOrZero(rb) - kSelfPoseSlackUm);
}

// The value of one posed member pair: the geometry less the pose slack.
std::int32_t MemberValue(const Vec3Um& a, std::int32_t ra, const Vec3Um& b, std::int32_t rb) {
  return fx::SubSat(SphereSphereClearanceUm(a, ra, b, rb), kSelfPoseSlackUm);
}

// Link l at `pose`: within the slack, and its posed link bound's centre,
// remembered for the pose.
bool SeePose(SelfScratch& s, std::uint32_t l, const PoseUm& pose) {
  if (!s.seen_valid[l] || !(s.seen_pose[l] == pose)) {
    s.seen_pose[l] = pose;
    s.seen_within_slack[l] = PoseWithinSlack(pose);
    s.seen_link_centre[l] = Apply(pose, s.link_bound[l].centre_um);
    s.seen_valid[l] = true;
  }
  return s.seen_within_slack[l];
}

void NextEpoch(SelfScratch& s) {
  if (++s.epoch != 0) return;
  for (auto& e : s.cluster_epoch) e = 0;  // wrapped: forget every pass (bounded, once in 2^32)
  for (auto& e : s.bound_epoch) e = 0;
  s.epoch = 1;
}

// Every sphere pair of links a and b, exactly (no culling).
std::int32_t ExactPair(const LinkModel& la, const PoseUm& pa, const LinkModel& lb, const PoseUm& pb,
                       WorkCounter& work) {
  std::int32_t v = fx::kInt32Max;
  if (la.spheres == nullptr || lb.spheres == nullptr) return v;
  for (std::uint32_t i = 0; i < la.sphere_count; ++i) {
    const Vec3Um p = Apply(pa, la.spheres[i].centre_um);
    for (std::uint32_t j = 0; j < lb.sphere_count; ++j) {
      ++work.sphere_pair_tests;
      v = fx::Min(v,
                  MemberValue(p, la.spheres[i].radius_um, Apply(pb, lb.spheres[j].centre_um), lb.spheres[j].radius_um));
    }
  }
  return v;
}

// One pair on the culled path: links a and b with their bounds built and
// their poses within the slack.
class CulledPair {
 public:
  CulledPair(const ManipulatorModel& model, const ClusterBounds& clusters, SelfScratch& s, const PoseUm* poses,
             std::int32_t exact_below_um, WorkCounter& work)
      : model_(model),
        clusters_(clusters),
        s_(s),
        poses_(poses),
        t_(exact_below_um),
        best_(exact_below_um),
        work_(work) {}

  std::int32_t Evaluate(std::uint32_t a, std::uint32_t b) {
    const SphereUm& ba = s_.link_bound[a];
    const SphereUm& bb = s_.link_bound[b];
    const Vec3Um& ca = s_.seen_link_centre[a];  // SeePose ran for both
    const Vec3Um& cb = s_.seen_link_centre[b];
    ++work_.sphere_pair_tests;
    if (SpheresApart(ca, ba.radius_um, cb, bb.radius_um, Margin())) return Floor(ca, ba.radius_um, cb, bb.radius_um);
    PoseBounds(a);
    PoseBounds(b);
    std::int32_t v = fx::kInt32Max;
    for (std::uint32_t i = 0; i < clusters_.count[a]; ++i) {  // <= kMaxClusters in all
      const std::uint32_t g = clusters_.first[a] + i;
      ++work_.sphere_pair_tests;
      const std::int32_t rg = clusters_.bound[g].radius_um;
      if (SpheresApart(s_.posed_bound[g], rg, cb, bb.radius_um, Margin())) {
        v = fx::Min(v, Floor(s_.posed_bound[g], rg, cb, bb.radius_um));
        continue;
      }
      for (std::uint32_t j = 0; j < clusters_.count[b]; ++j) {
        const std::uint32_t h = clusters_.first[b] + j;
        ++work_.sphere_pair_tests;
        const std::int32_t rh = clusters_.bound[h].radius_um;
        if (SpheresApart(s_.posed_bound[g], rg, s_.posed_bound[h], rh, Margin())) {
          v = fx::Min(v, Floor(s_.posed_bound[g], rg, s_.posed_bound[h], rh));
          continue;
        }
        v = fx::Min(v, Members(a, i, b, j));
      }
    }
    return v;
  }

 private:
  std::int64_t Margin() const { return std::int64_t{best_} + kSelfPoseSlackUm; }

  // What two spheres proven Margin() apart contribute: at least best_; while
  // nothing below T is found, the larger of T and their coarse bound, so
  // that a clear pair reports more than "at least T" (telemetry, and the
  // monitor's proof from the last setpoint). No square root.
  std::int32_t Floor(const Vec3Um& a, std::int32_t ra, const Vec3Um& b, std::int32_t rb) const {
    if (best_ < t_) return best_;
    return fx::Max(t_, CoarseValue(a, ra, b, rb));
  }

  void PoseBounds(std::uint32_t l) {
    if (s_.bound_epoch[l] == s_.epoch) return;
    for (std::uint32_t i = 0; i < clusters_.count[l]; ++i) {
      const std::uint32_t g = clusters_.first[l] + i;
      s_.posed_bound[g] = Apply(poses_[l], clusters_.bound[g].centre_um);
    }
    s_.bound_epoch[l] = s_.epoch;
  }

  // Cluster i of link l: its members' range, posed into the scratch once a pass.
  void Span(std::uint32_t l, std::uint32_t i, std::uint32_t& begin, std::uint32_t& end) {
    const LinkModel& link = model_.links[l];
    begin = i * kClusterSize;
    end = begin + kClusterSize < link.sphere_count ? begin + kClusterSize : link.sphere_count;
    const std::uint32_t g = clusters_.first[l] + i;
    if (s_.cluster_epoch[g] == s_.epoch) return;
    for (std::uint32_t m = begin; m < end; ++m) {
      s_.posed_sphere[s_.sphere_offset[l] + m] = Apply(poses_[l], link.spheres[m].centre_um);
    }
    s_.cluster_epoch[g] = s_.epoch;
  }

  // Cluster i of a against cluster j of b: each member of i against j's
  // bound first (16 tests instead of 256 when few members are near), then
  // against j's members, which are posed only when one is needed.
  std::int32_t Members(std::uint32_t a, std::uint32_t i, std::uint32_t b, std::uint32_t j) {
    std::uint32_t a0 = 0, a1 = 0, b0 = 0, b1 = 0;
    Span(a, i, a0, a1);
    const std::uint32_t h = clusters_.first[b] + j;
    const SphereUm* sa = model_.links[a].spheres;
    const SphereUm* sb = model_.links[b].spheres;
    const Vec3Um* pa = s_.posed_sphere + s_.sphere_offset[a];
    const Vec3Um* pb = s_.posed_sphere + s_.sphere_offset[b];
    bool b_posed = false;
    std::int32_t v = fx::kInt32Max;
    for (std::uint32_t m = a0; m < a1; ++m) {  // <= kClusterSize each
      ++work_.sphere_pair_tests;
      const std::int32_t rh = clusters_.bound[h].radius_um;
      if (SpheresApart(pa[m], sa[m].radius_um, s_.posed_bound[h], rh, Margin())) {
        v = fx::Min(v, Floor(pa[m], sa[m].radius_um, s_.posed_bound[h], rh));
        continue;
      }
      if (!b_posed) Span(b, j, b0, b1);
      b_posed = true;
      for (std::uint32_t n = b0; n < b1; ++n) {
        ++work_.sphere_pair_tests;
        if (SpheresApart(pa[m], sa[m].radius_um, pb[n], sb[n].radius_um, Margin())) {
          v = fx::Min(v, Floor(pa[m], sa[m].radius_um, pb[n], sb[n].radius_um));
          continue;
        }
        const std::int32_t value = MemberValue(pa[m], sa[m].radius_um, pb[n], sb[n].radius_um);
        v = fx::Min(v, value);
        best_ = fx::Min(best_, value);
      }
    }
    return v;
  }

  const ManipulatorModel& model_;
  const ClusterBounds& clusters_;
  SelfScratch& s_;
  const PoseUm* poses_;
  std::int32_t t_;
  // The least value found so far in this pass (T to start): a pair, cluster
  // or member proven at least best_ + slack apart cannot lower the minimum,
  // so it is skipped, and square roots are taken only for values that do.
  std::int32_t best_;
  WorkCounter& work_;
};

}  // namespace

// Entries first: |R_ij| <= 1.25 * 2^30, so each |G_ij| < 4.7 * 2^60 and the
// row sum, checked after every term, stays below 6 * 2^60 < 2^63.
bool PoseWithinSlack(const PoseUm& pose) {
  constexpr std::uint32_t kEntryLimit = (1u << 30) + (1u << 28);
  const auto& r = pose.rotation.m;
  for (const auto& row : r) {
    for (const std::int32_t v : row) {
      if (fx::AbsU32(v) > kEntryLimit) return false;
    }
  }
  constexpr std::int64_t kLimit = (std::int64_t{1} << 60) + (std::int64_t{1} << 40);
  for (int i = 0; i < 3; ++i) {
    std::int64_t row = 0;
    for (int j = 0; j < 3; ++j) {
      const std::int64_t g =
          std::int64_t{r[0][i]} * r[0][j] + std::int64_t{r[1][i]} * r[1][j] + std::int64_t{r[2][i]} * r[2][j];
      row += fx::Abs64(g);
      if (row > kLimit) return false;
    }
  }
  return true;
}

std::int64_t CoarseDistanceUm(const Vec3Um& a, const Vec3Um& b) {
  const std::int64_t dx = AbsDiff(a.x, b.x), dy = AbsDiff(a.y, b.y), dz = AbsDiff(a.z, b.z);
  const std::int64_t most = dx > dy ? (dx > dz ? dx : dz) : (dy > dz ? dy : dz);
  const std::int64_t l1 = ((dx + dy + dz) * 37837) >> 16;
  return most > l1 ? most : l1;
}

std::int32_t SphereSphereClearanceUm(const Vec3Um& a, std::int32_t ra, const Vec3Um& b, std::int32_t rb) {
  const std::int64_t dx = AbsDiff(a.x, b.x), dy = AbsDiff(a.y, b.y), dz = AbsDiff(a.z, b.z);
  const std::int64_t most = dx > dy ? (dx > dz ? dx : dz) : (dy > dz ? dy : dz);
  std::int64_t distance = most;  // <= |a - b|: stands for it beyond the exact range
  if (most < kExactAxisLimit) {
    const std::uint64_t sq = static_cast<std::uint64_t>(dx * dx) + static_cast<std::uint64_t>(dy * dy) +
                             static_cast<std::uint64_t>(dz * dz);  // < 3 * 2^62
    distance = fx::Isqrt64(sq);
  }
  return fx::SaturateToInt32(distance - RadiusOrZero(ra) - RadiusOrZero(rb));
}

bool SpheresApart(const Vec3Um& a, std::int32_t ra, const Vec3Um& b, std::int32_t rb, std::int64_t margin_um) {
  // Each radius < 2^31 and the margin any int64 a caller passes within ±2^40:
  // the sum is far inside int64.
  if (margin_um > (std::int64_t{1} << 40)) return false;
  if (margin_um < -(std::int64_t{1} << 40)) return true;
  const std::int64_t sum = RadiusOrZero(ra) + RadiusOrZero(rb) + margin_um;
  if (sum <= 0) return true;
  const std::int64_t dx = AbsDiff(a.x, b.x), dy = AbsDiff(a.y, b.y), dz = AbsDiff(a.z, b.z);
  if (dx >= sum || dy >= sum || dz >= sum) return true;
  if (sum >= kExactAxisLimit) return false;  // the squares could overflow: not proven
  // Every |d| < sum < 2^31: the squares sum below 3 * 2^62 < 2^64, sum^2 < 2^62.
  const std::uint64_t sq =
      static_cast<std::uint64_t>(dx * dx) + static_cast<std::uint64_t>(dy * dy) + static_cast<std::uint64_t>(dz * dz);
  return sq >= static_cast<std::uint64_t>(sum * sum);
}

void BuildSelfBounds(const ManipulatorModel& model, const ClusterBounds& clusters, SelfScratch& s) {
  std::uint32_t offset = 0;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) {
    s.link_bound_ok[l] = false;
    s.seen_valid[l] = false;
    s.sphere_offset[l] = 0;
    s.bound_epoch[l] = 0;
    if (l >= model.LinkCount() || l >= clusters.link_count || clusters.count[l] == 0) continue;
    const LinkModel& link = model.links[l];
    if (clusters.spheres[l] != link.spheres || clusters.sphere_count[l] != link.sphere_count) continue;
    if (link.sphere_count > kMaxSpheres - offset) continue;  // the posed cache would not hold it
    if (!BoundSphereSet(clusters.bound + clusters.first[l], clusters.count[l], s.link_bound[l])) continue;
    s.link_bound_ok[l] = true;
    s.sphere_offset[l] = offset;
    offset += link.sphere_count;
  }
  for (auto& e : s.cluster_epoch) e = 0;
  s.epoch = 0;
}

SelfClearance EvaluateSelfClearance(const ManipulatorModel& model, const ClusterBounds& clusters, SelfScratch& s,
                                    std::uint32_t pair_mask, const PoseUm* poses, std::int32_t exact_below_um,
                                    bool exact, WorkCounter& work) {
  SelfClearance out{fx::kInt32Max, kNoSelfPair};
  const std::uint32_t mask = pair_mask & SelfPairsAllowed(model.LinkCount());
  if (mask == 0) return out;
  NextEpoch(s);
  CulledPair culled(model, clusters, s, poses, exact_below_um, work);
  std::uint32_t index = 0;
  for (std::uint32_t a = 0; a < kMaxLinks; ++a) {
    for (std::uint32_t b = a + 1; b < kMaxLinks; ++b, ++index) {
      if (((mask >> index) & 1u) == 0) continue;
      const bool cull =
          !exact && s.link_bound_ok[a] && s.link_bound_ok[b] && SeePose(s, a, poses[a]) && SeePose(s, b, poses[b]);
      const std::int32_t v =
          cull ? culled.Evaluate(a, b) : ExactPair(model.links[a], poses[a], model.links[b], poses[b], work);
      if (v < out.min_um) out = {v, static_cast<std::uint8_t>(index)};
    }
  }
  return out;
}

}  // namespace core
