#include "host_tests/reference/reference_filter.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ref {
namespace {

int Sign(double v) { return (v > 0) - (v < 0); }

bool IsZero(const Vec3& v) { return v.x == 0 && v.y == 0 && v.z == 0; }

// §3.1 with our back-out rule: clear of k, or already below k and not worse.
bool Acceptable(double candidate, double current, double k, Margins& m) {
  m.CompareToK(candidate, k);
  if (candidate >= k) return true;
  m.CompareToK(current, k);
  if (current >= k) return false;
  m.CompareEstimates(candidate, current);
  return candidate >= current;
}

}  // namespace

void Margins::CompareToK(double f, double k) { k_gap_um = std::min(k_gap_um, std::fabs(f - k)); }

void Margins::CompareEstimates(double a, double b) {
  if (a == b) return;  // an exact tie (including -inf against -inf)
  estimate_gap_um = std::min(estimate_gap_um, std::fabs(a - b));
}

void Margins::Face(double gap_um) {
  if (gap_um > 0) face_gap_um = std::min(face_gap_um, gap_um);
}

RefPose FromCore(const core::PoseUm& pose) {
  RefPose p;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p.r[i][j] = static_cast<double>(pose.rotation.m[i][j]) / 1073741824.0;
  p.t = ToRef(pose.translation_um);
  return p;
}

Vec3 Apply(const RefPose& pose, const Vec3& l) {
  return {pose.r[0][0] * l.x + pose.r[0][1] * l.y + pose.r[0][2] * l.z + pose.t.x,
          pose.r[1][0] * l.x + pose.r[1][1] * l.y + pose.r[1][2] * l.z + pose.t.y,
          pose.r[2][0] * l.x + pose.r[2][1] * l.y + pose.r[2][2] * l.z + pose.t.z};
}

RefModel FromCore(const core::ManipulatorModel& model) {
  RefModel out;
  for (std::uint32_t l = 0; l < model.link_count; ++l) {
    RefLink link;
    link.mode = model.links[l].mode;
    for (std::uint32_t s = 0; s < model.links[l].sphere_count; ++s) {
      const core::SphereUm& sp = model.links[l].spheres[s];
      link.spheres.push_back({ToRef(sp.centre_um), static_cast<double>(sp.radius_um)});
    }
    out.push_back(link);
  }
  return out;
}

RefMap::RefMap(const Scene& scene, const core::VoxelGridGeometry& geometry, bool quantised)
    : scene_(&scene),
      g_(geometry),
      quantised_(quantised),
      half_diagonal_um_(static_cast<double>(geometry.voxel_um) * std::sqrt(3.0) / 2.0) {}

RefMap::RefMap(const core::VoxelGridGeometry& geometry, std::vector<std::uint8_t> codes)
    : scene_(nullptr),
      codes_(std::move(codes)),
      g_(geometry),
      quantised_(true),
      half_diagonal_um_(static_cast<double>(geometry.voxel_um) * std::sqrt(3.0) / 2.0) {}

bool RefMap::Locate(const Vec3& p, std::int64_t v[3], Margins* margins) const {
  const double rho = g_.voxel_um;
  const double rel[3] = {p.x - g_.origin_um.x, p.y - g_.origin_um.y, p.z - g_.origin_um.z};
  const std::int64_t n[3] = {g_.nx, g_.ny, g_.nz};
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    const double cell = std::floor(rel[a] / rho);
    const double offset = rel[a] - cell * rho;
    if (margins != nullptr) margins->Face(std::min(offset, rho - offset));
    v[a] = static_cast<std::int64_t>(cell);
    if (v[a] < 0 || v[a] >= n[a]) inside = false;
  }
  return inside;
}

double RefMap::D(std::int64_t i, std::int64_t j, std::int64_t k) const {
  if (i < 0 || j < 0 || k < 0 || i >= g_.nx || j >= g_.ny || k >= g_.nz) return 0;
  if (scene_ == nullptr) {
    return static_cast<double>(codes_[static_cast<std::size_t>(i + g_.nx * (j + g_.ny * k))]) * g_.code_step_um;
  }
  const double d = scene_->DistanceUm(VoxelCentreUm(g_, i, j, k));
  if (!quantised_) return d;
  return static_cast<double>(QuantiseCode(d, g_.code_step_um)) * g_.code_step_um;
}

double RefMap::PointClearanceUm(const Vec3& p, Margins* margins) const {
  std::int64_t v[3];
  if (!Locate(p, v, margins)) return -kInf;
  return D(v[0], v[1], v[2]) - half_diagonal_um_;
}

double RefMap::SphereClearanceUm(const Vec3& c, double r_um, Margins* margins) const {
  std::int64_t v[3];
  if (!Locate(c, v, margins)) return -kInf;
  return (D(v[0], v[1], v[2]) - r_um) - half_diagonal_um_;
}

RefLambda RefSlipperyMask(const RefMap& map, const std::int64_t v[3], const Vec3& d) {
  const int sx = Sign(d.x);
  const int sy = Sign(d.y);
  const int sz = Sign(d.z);
  const double here = map.D(v[0], v[1], v[2]);
  auto lower = [&](int i, int j, int k) { return map.D(v[0] + i, v[1] + j, v[2] + k) < here; };
  // The paper's in-place form: a live component is commanded and not yet
  // removed; an uncommanded one keeps λ = 1 but takes no part.
  bool lx = sx != 0;
  bool ly = sy != 0;
  bool lz = sz != 0;
  const bool fx = lx && lower(sx, 0, 0);
  const bool fy = ly && lower(0, sy, 0);
  const bool fz = lz && lower(0, 0, sz);
  lx = lx && !fx;
  ly = ly && !fy;
  lz = lz && !fz;
  const double ax = std::fabs(d.x);
  const double ay = std::fabs(d.y);
  const double az = std::fabs(d.z);
  if (lx && ly && lower(sx, sy, 0)) (ax >= ay ? ly : lx) = false;
  if (lx && lz && lower(sx, 0, sz)) (ax >= az ? lz : lx) = false;
  if (ly && lz && lower(0, sy, sz)) (ay >= az ? lz : ly) = false;
  if (lx && ly && lz && lower(sx, sy, sz)) {
    if (ax >= ay && ax >= az) {
      ly = lz = false;
    } else if (ay >= ax && ay >= az) {
      lx = lz = false;
    } else {
      lx = ly = false;
    }
  }
  return {sx == 0 || lx, sy == 0 || ly, sz == 0 || lz};
}

RefClearance Evaluate(const RefMap& map, const RefModel& model, const std::vector<RefPose>& poses, Margins* margins) {
  RefClearance c;
  for (std::size_t l = 0; l < model.size(); ++l) {
    double link_min = kInf;
    c.sphere_um.emplace_back();
    for (const RefSphere& s : model[l].spheres) {
      const double f = map.SphereClearanceUm(Apply(poses[l], s.centre_um), s.radius_um, margins);
      c.sphere_um.back().push_back(f);
      link_min = std::min(link_min, f);
    }
    c.link_um.push_back(link_min);
    c.manipulator_um = std::min(c.manipulator_um, link_min);
  }
  return c;
}

RefPoseProvider TranslateOneLinkRef(const std::vector<RefPose>& current, std::size_t link) {
  return [current, link](const Vec3& t, bool, std::vector<RefPose>& out) {
    out = current;
    out[link].t = out[link].t + t;
    return true;
  };
}

RefFilterResult RefFilterCommand(const RefMap& map, const RefModel& model, const std::vector<RefPose>& current,
                                 const Vec3& command, double k, std::size_t commanded_link,
                                 const RefPoseProvider& poses_for) {
  RefFilterResult r;
  Margins& m = r.margins;
  const RefClearance now = Evaluate(map, model, current, &m);
  r.current_um = now.manipulator_um;
  r.accepted_um = now.manipulator_um;
  auto zero = [&](core::FilterOutcome outcome) {
    r.outcome = outcome;
    r.command_um = {};
    return r;
  };
  if (commanded_link >= model.size()) return zero(core::FilterOutcome::kUnreachable);

  std::vector<RefPose> poses;
  if (!poses_for(command, true, poses)) return zero(core::FilterOutcome::kUnreachable);
  const RefClearance cand = Evaluate(map, model, poses, &m);
  r.candidate_um = cand.manipulator_um;
  std::vector<bool> contact(model[commanded_link].spheres.size(), false);
  for (std::size_t s = 0; s < contact.size(); ++s) {
    const double f = cand.sphere_um[commanded_link][s];
    m.CompareToK(f, k);
    contact[s] = f < k;
    r.contact_spheres += contact[s] ? 1 : 0;
  }
  if (Acceptable(cand.manipulator_um, now.manipulator_um, k, m)) {
    r.outcome = cand.manipulator_um >= k ? core::FilterOutcome::kFree : core::FilterOutcome::kBackOut;
    r.command_um = command;
    r.accepted_um = cand.manipulator_um;
    return r;
  }
  const RefLink& moving = model[commanded_link];
  if (moving.mode == core::LinkMode::kSticky || r.contact_spheres == 0) return zero(core::FilterOutcome::kStuck);

  // §3.2, model: λ is the minimum over the spheres that would collide, each
  // judged at its voxel at X_m.
  RefLambda lambda;
  for (std::size_t s = 0; s < contact.size(); ++s) {
    if (!contact[s]) continue;
    std::int64_t v[3];
    if (!map.Locate(Apply(current[commanded_link], moving.spheres[s].centre_um), v, &m)) {
      lambda = {false, false, false};
      break;
    }
    const RefLambda one = RefSlipperyMask(map, v, command);
    lambda = {lambda.x && one.x, lambda.y && one.y, lambda.z && one.z};
  }
  r.lambda = lambda;
  const Vec3 filtered{lambda.x ? command.x : 0, lambda.y ? command.y : 0, lambda.z ? command.z : 0};
  if (IsZero(filtered)) return zero(core::FilterOutcome::kSlipBlocked);
  if (!poses_for(filtered, false, poses)) return zero(core::FilterOutcome::kUnreachable);
  const RefClearance again = Evaluate(map, model, poses, &m);
  if (!Acceptable(again.manipulator_um, now.manipulator_um, k, m)) return zero(core::FilterOutcome::kRecheckFailed);
  r.outcome = core::FilterOutcome::kSlid;
  r.command_um = filtered;
  r.accepted_um = again.manipulator_um;
  return r;
}

}  // namespace ref
