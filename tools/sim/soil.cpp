#include "tools/sim/soil.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include "core/kinematics/excavator_kinematics.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::sim {
namespace {

bool Finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Vec3 Lerp(const Vec3& a, const Vec3& b, double t) { return a + (b - a) * t; }

Vec3 ToM(const core::Vec3Um& v) { return {UmToM(v.x), UmToM(v.y), UmToM(v.z)}; }

std::string TraceName(const RunTrace& trace) {
  return trace.scenario_name.empty() ? std::string("run trace") : "run trace of " + trace.scenario_name;
}

// The parameter interval s in [0, 1] where |f0 - s * df| <= m; empty when lo > hi.
void Restrict(double f0, double df, double m, double& lo, double& hi) {
  if (std::fabs(df) < 1e-15) {
    if (std::fabs(f0) > m) {
      lo = 1;
      hi = 0;
    }
    return;
  }
  double a = (f0 - m) / df, b = (f0 + m) / df;
  if (a > b) std::swap(a, b);
  lo = std::max(lo, a);
  hi = std::min(hi, b);
}

// Index range of cells whose centres may lie in [lo, hi] along one axis.
bool CellRange(double lo, double hi, double origin, double cell, std::size_t n, std::size_t& first, std::size_t& last) {
  const double a = std::ceil((lo - origin) / cell - 0.5);
  const double b = std::floor((hi - origin) / cell - 0.5);
  if (b < 0 || a > static_cast<double>(n) - 1 || a > b) return false;
  first = static_cast<std::size_t>(std::max(a, 0.0));
  last = static_cast<std::size_t>(std::min(b, static_cast<double>(n) - 1));
  return true;
}

}  // namespace

double AngleToRad(core::BinaryAngle a) { return static_cast<double>(a.raw) * (2.0 * std::numbers::pi / 4294967296.0); }

std::optional<std::size_t> SoilGrid::CellAt(double x_m, double y_m) const {
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !(cell_m > 0)) return std::nullopt;
  const double fx = std::floor((x_m - x0_m) / cell_m);
  const double fy = std::floor((y_m - y0_m) / cell_m);
  if (fx < 0 || fy < 0 || fx >= static_cast<double>(nx) || fy >= static_cast<double>(ny)) return std::nullopt;
  return Index(static_cast<std::size_t>(fx), static_cast<std::size_t>(fy));
}

void ValidateTrace(const RunTrace& trace) {
  const std::string name = TraceName(trace);
  if (trace.samples.empty()) throw ToolError(name, "samples", "the trace has no samples (the run produced no cycles)");
  if (!std::isfinite(trace.period_s) || !(trace.period_s > 0)) {
    throw ToolError(name, "period_s", "expected a finite period > 0, found " + std::to_string(trace.period_s));
  }
  if (!std::isfinite(trace.k_m)) throw ToolError(name, "k_m", "expected a finite k");
  if (trace.link_spheres.size() > core::kExcavatorLinkCount) {
    throw ToolError(name, "link_spheres",
                    "expected at most " + std::to_string(core::kExcavatorLinkCount) +
                        " links (the excavator chain), found " + std::to_string(trace.link_spheres.size()));
  }
  for (std::size_t l = 0; l < trace.link_spheres.size(); ++l) {
    for (std::size_t s = 0; s < trace.link_spheres[l].size(); ++s) {
      if (trace.link_spheres[l][s].radius_um < 0) {
        throw ToolError(name, "link_spheres[" + std::to_string(l) + "][" + std::to_string(s) + "]",
                        "negative sphere radius");
      }
    }
  }
  for (std::size_t i = 0; i < trace.samples.size(); ++i) {
    const TraceSample& s = trace.samples[i];
    if (!Finite(s.teeth_m) || !std::isfinite(s.attitude_rad)) {
      throw ToolError(name, "samples[" + std::to_string(i) + "]",
                      "non-finite teeth position or attitude (x=" + std::to_string(s.teeth_m.x) +
                          ", y=" + std::to_string(s.teeth_m.y) + ", z=" + std::to_string(s.teeth_m.z) + ")");
    }
    if (!trace.phases.empty() && s.phase >= trace.phases.size()) {
      throw ToolError(name, "samples[" + std::to_string(i) + "].phase",
                      "phase index " + std::to_string(s.phase) + " but the trace has " +
                          std::to_string(trace.phases.size()) + " phases");
    }
  }
}

std::vector<std::vector<WorldSphere>> PoseSpheres(const RunTrace& trace, const core::JointAngles& q) {
  const core::ExcavatorPoses poses = core::ForwardKinematics(trace.params, q);
  const std::size_t links = std::min<std::size_t>(trace.link_spheres.size(), core::kExcavatorLinkCount);
  std::vector<std::vector<WorldSphere>> out(links);
  for (std::size_t l = 0; l < links; ++l) {
    out[l].reserve(trace.link_spheres[l].size());
    for (const core::SphereUm& s : trace.link_spheres[l]) {
      out[l].push_back({ToM(core::Apply(poses.link[l], s.centre_um)), UmToM(s.radius_um)});
    }
  }
  return out;
}

double BucketEdgeWidthM(const std::vector<core::SphereUm>& spheres, std::int32_t bucket_length_um) {
  // Chords of the teeth line through each sphere, as y intervals.
  std::vector<std::pair<double, double>> chords;
  for (const core::SphereUm& s : spheres) {
    const double dx = UmToM(static_cast<std::int64_t>(s.centre_um.x) - bucket_length_um);
    const double dz = UmToM(s.centre_um.z);
    const double r = UmToM(s.radius_um);
    const double h2 = r * r - dx * dx - dz * dz;
    if (h2 <= 0) continue;
    const double h = std::sqrt(h2);
    const double cy = UmToM(s.centre_um.y);
    chords.emplace_back(cy - h, cy + h);
  }
  std::sort(chords.begin(), chords.end());
  // The connected run of chords that covers the teeth point (y = 0).
  double lo = 0, hi = 0;
  bool found = false;
  for (std::size_t i = 0; i < chords.size();) {
    double a = chords[i].first, b = chords[i].second;
    std::size_t j = i + 1;
    while (j < chords.size() && chords[j].first <= b) b = std::max(b, chords[j++].second);
    if (a <= 0 && b >= 0) {
      lo = a;
      hi = b;
      found = true;
      break;
    }
    i = j;
  }
  if (!found) {
    throw ToolError("machine model", "bucket spheres",
                    "no bucket sphere covers the teeth point, so the cutting edge's width cannot be measured; "
                    "give the bucket width explicitly");
  }
  // Centred at the teeth and inside the spheres on both sides.
  return 2.0 * std::min(-lo, hi);
}

SoilModel::SoilModel(const site::Site& site, const SoilOptions& options) : options_(options) {
  const std::string file = site.path.empty() ? "site " + site.name : site.path;
  if (!std::isfinite(options.cell_m) || !(options.cell_m > 0)) {
    throw ToolError(file, "soil cell", "expected a cell size > 0 m, found " + std::to_string(options.cell_m));
  }
  const Vec3& o = site.grid.origin_m;
  const Vec3& e = site.grid.extent_m;
  if (!Finite(o) || !Finite(e) || !(e.x > 0) || !(e.y > 0)) {
    throw ToolError(file, "grid", "the mapped box is empty or non-finite; the soil needs an x-y region");
  }
  grid_.x0_m = o.x;
  grid_.y0_m = o.y;
  grid_.cell_m = options.cell_m;
  grid_.nx = static_cast<std::size_t>(std::ceil(e.x / options.cell_m - 1e-9));
  grid_.ny = static_cast<std::size_t>(std::ceil(e.y / options.cell_m - 1e-9));
  Init([&site](double x, double y) { return site.soil.SurfaceZ(x, y); }, file);
}

SoilModel::SoilModel(const SoilGrid& grid, const std::function<double(double, double)>& initial_z_m,
                     const SoilOptions& options)
    : grid_(grid), options_(options) {
  if (!std::isfinite(grid.cell_m) || !(grid.cell_m > 0)) {
    throw ToolError("soil", "cell_m", "expected a cell size > 0 m, found " + std::to_string(grid.cell_m));
  }
  if (!std::isfinite(grid.x0_m) || !std::isfinite(grid.y0_m)) throw ToolError("soil", "origin", "non-finite origin");
  options_.cell_m = grid.cell_m;
  Init(initial_z_m, "soil");
}

void SoilModel::Init(const std::function<double(double, double)>& initial_z_m, const std::string& what) {
  if (grid_.nx == 0 || grid_.ny == 0) throw ToolError(what, "soil grid", "the soil grid has no cells");
  if (grid_.nx > options_.max_cells / grid_.ny) {
    throw ToolError(what, "soil grid",
                    std::to_string(grid_.nx) + " x " + std::to_string(grid_.ny) + " cells exceed the limit of " +
                        std::to_string(options_.max_cells) + "; use a larger soil cell");
  }
  edge_thickness_m_ = options_.edge_thickness_m < 0 ? grid_.cell_m : options_.edge_thickness_m;
  if (!std::isfinite(edge_thickness_m_)) throw ToolError(what, "edge_thickness_m", "non-finite edge thickness");
  initial_.resize(grid_.nx * grid_.ny);
  max_z_m_ = -std::numeric_limits<double>::infinity();
  for (std::size_t iy = 0; iy < grid_.ny; ++iy) {
    for (std::size_t ix = 0; ix < grid_.nx; ++ix) {
      const double z = initial_z_m(grid_.CentreX(ix), grid_.CentreY(iy));
      if (!std::isfinite(z)) {
        throw ToolError(what, "soil",
                        "non-finite ground height at x=" + std::to_string(grid_.CentreX(ix)) +
                            " y=" + std::to_string(grid_.CentreY(iy)));
      }
      initial_[grid_.Index(ix, iy)] = z;
      max_z_m_ = std::max(max_z_m_, z);
    }
  }
  current_ = initial_;
}

std::optional<double> SoilModel::InitialZAt(double x_m, double y_m) const {
  const auto i = grid_.CellAt(x_m, y_m);
  if (!i) return std::nullopt;
  return initial_[*i];
}

std::optional<double> SoilModel::ZAt(double x_m, double y_m) const {
  const auto i = grid_.CellAt(x_m, y_m);
  if (!i) return std::nullopt;
  return current_[*i];
}

double SoilModel::RemovedVolumeM3() const {
  double v = 0;
  for (std::size_t i = 0; i < current_.size(); ++i) v += initial_[i] - current_[i];
  return v * grid_.CellAreaM2();
}

double SoilModel::CutAreaM2(double min_depth_m) const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < current_.size(); ++i) n += (initial_[i] - current_[i] > min_depth_m) ? 1 : 0;
  return static_cast<double>(n) * grid_.CellAreaM2();
}

double SoilModel::MaxCutDepthM() const {
  double d = 0;
  for (std::size_t i = 0; i < current_.size(); ++i) d = std::max(d, initial_[i] - current_[i]);
  return d;
}

void SoilModel::SweepEdge(const Vec3& teeth0, const Vec3& lateral0, const Vec3& teeth1, const Vec3& lateral1,
                          double width_m) {
  if (!Finite(teeth0) || !Finite(teeth1) || !Finite(lateral0) || !Finite(lateral1) || !std::isfinite(width_m)) {
    throw ToolError("soil", "cutting edge", "non-finite teeth position, direction or width");
  }
  if (width_m < 0) throw ToolError("soil", "cutting edge", "negative edge width");
  const Vec3 l0 = Normalized(lateral0);
  Vec3 l1 = Normalized(lateral1);
  if (Norm(l0) == 0 || Norm(l1) == 0) throw ToolError("soil", "cutting edge", "zero lateral direction");
  // The segment is symmetric: a flipped direction is the same edge.
  if (Dot(l0, l1) < 0) l1 = l1 * -1.0;
  const double half = 0.5 * width_m;
  const double angle = std::acos(std::clamp(Dot(l0, l1), -1.0, 1.0));
  // Sub-steps so that the edge's ends move at most a quarter cell by rotation.
  const double steps = std::ceil(angle * half / (0.25 * grid_.cell_m));
  const std::size_t n = static_cast<std::size_t>(std::clamp(steps, 1.0, 4096.0));
  for (std::size_t j = 0; j < n; ++j) {
    const double a = static_cast<double>(j) / static_cast<double>(n);
    const double b = static_cast<double>(j + 1) / static_cast<double>(n);
    Vec3 l = Normalized(Lerp(l0, l1, 0.5 * (a + b)));
    if (Norm(l) == 0) l = l0;
    SweepParallel(Lerp(teeth0, teeth1, a), Lerp(teeth0, teeth1, b), l, half);
  }
}

// One sub-step with a fixed edge direction: the band swept by the strip
// {T + u L + v N : |u| <= half, |v| <= thickness / 2}, T from ta to tb. For
// each cell centre the feasible times form an interval; the edge is lowest at
// one of its ends (its height is linear in time).
void SoilModel::SweepParallel(const Vec3& ta, const Vec3& tb, const Vec3& lateral, double half) {
  const double ax = lateral.x, ay = lateral.y;
  const double a2 = ax * ax + ay * ay;
  if (a2 < 1e-12) return;  // a vertical edge sweeps no area
  const double an = std::sqrt(a2);
  const double nx = -ay / an, ny = ax / an;  // horizontal, perpendicular to the edge
  const double tv = 0.5 * edge_thickness_m_;
  const Vec3 d = tb - ta;
  // Lowest point of the edge over the sub-step: nothing to do above the ground.
  const double edge_dz = std::fabs(lateral.z) * half;
  if (std::min(ta.z, tb.z) - edge_dz >= max_z_m_) return;

  const double ex = std::fabs(ax) * half + std::fabs(nx) * tv;
  const double ey = std::fabs(ay) * half + std::fabs(ny) * tv;
  std::size_t ix0, ix1, iy0, iy1;
  if (!CellRange(std::min(ta.x, tb.x) - ex, std::max(ta.x, tb.x) + ex, grid_.x0_m, grid_.cell_m, grid_.nx, ix0, ix1) ||
      !CellRange(std::min(ta.y, tb.y) - ey, std::max(ta.y, tb.y) + ey, grid_.y0_m, grid_.cell_m, grid_.ny, iy0, iy1)) {
    return;
  }
  const double du = (d.x * ax + d.y * ay) / a2;
  const double dv = d.x * nx + d.y * ny;
  for (std::size_t iy = iy0; iy <= iy1; ++iy) {
    const double ry = grid_.CentreY(iy) - ta.y;
    for (std::size_t ix = ix0; ix <= ix1; ++ix) {
      const double rx = grid_.CentreX(ix) - ta.x;
      const double u0 = (rx * ax + ry * ay) / a2;
      const double v0 = rx * nx + ry * ny;
      double lo = 0, hi = 1;
      Restrict(u0, du, half, lo, hi);
      Restrict(v0, dv, tv, lo, hi);
      if (lo > hi) continue;
      const auto z_at = [&](double s) { return ta.z + s * d.z + (u0 - s * du) * lateral.z; };
      const double z = std::min(z_at(lo), z_at(hi));
      double& h = current_[grid_.Index(ix, iy)];
      if (h > z) h = z;
    }
  }
}

void SoilModel::CarveSphere(const Vec3& c, double r) {
  if (!Finite(c) || !std::isfinite(r)) throw ToolError("soil", "bucket sphere", "non-finite sphere");
  if (r <= 0 || c.z - r >= max_z_m_) return;
  std::size_t ix0, ix1, iy0, iy1;
  if (!CellRange(c.x - r, c.x + r, grid_.x0_m, grid_.cell_m, grid_.nx, ix0, ix1) ||
      !CellRange(c.y - r, c.y + r, grid_.y0_m, grid_.cell_m, grid_.ny, iy0, iy1)) {
    return;
  }
  const double r2 = r * r;
  for (std::size_t iy = iy0; iy <= iy1; ++iy) {
    const double dy = grid_.CentreY(iy) - c.y;
    for (std::size_t ix = ix0; ix <= ix1; ++ix) {
      const double dx = grid_.CentreX(ix) - c.x;
      const double h2 = r2 - dx * dx - dy * dy;
      if (h2 <= 0) continue;
      const double bottom = c.z - std::sqrt(h2);
      double& h = current_[grid_.Index(ix, iy)];
      if (h > bottom) h = bottom;
    }
  }
}

void SoilModel::CutAlong(const RunTrace& trace) {
  ValidateTrace(trace);
  const std::string name = TraceName(trace);
  if (trace.link_spheres.size() <= core::kLinkBucket) {
    throw ToolError(name, "link_spheres",
                    "the trace has no bucket link (expected " + std::to_string(core::kLinkBucket + 1) +
                        " links, found " + std::to_string(trace.link_spheres.size()) + ")");
  }
  const std::vector<core::SphereUm>& bucket = trace.link_spheres[core::kLinkBucket];
  if (options_.bucket_width_m > 0) {
    if (!std::isfinite(options_.bucket_width_m)) throw ToolError(name, "bucket_width_m", "non-finite bucket width");
    edge_width_m_ = options_.bucket_width_m;
  } else {
    edge_width_m_ = BucketEdgeWidthM(bucket, trace.params.bucket_length_um);
  }
  const double carve_step = options_.body_carve_step_m > 0 ? options_.body_carve_step_m : 0.25 * grid_.cell_m;

  Vec3 prev_teeth{}, prev_lateral{};
  std::vector<Vec3> last_carve;  // bucket sphere centres at the last carve
  std::vector<Vec3> centres(bucket.size());
  for (std::size_t i = 0; i < trace.samples.size(); ++i) {
    const TraceSample& s = trace.samples[i];
    const core::ExcavatorPoses poses = core::ForwardKinematics(trace.params, s.actual);
    const core::PoseUm& pose = poses.link[core::kLinkBucket];
    // The bucket frame's y axis in the world: perpendicular to the arm plane.
    const double q30 = static_cast<double>(core::kQ30One);
    const Vec3 lateral{pose.rotation.m[0][1] / q30, pose.rotation.m[1][1] / q30, pose.rotation.m[2][1] / q30};
    if (i > 0) SweepEdge(prev_teeth, prev_lateral, s.teeth_m, lateral, edge_width_m_);
    prev_teeth = s.teeth_m;
    prev_lateral = lateral;

    if (!options_.cut_with_bucket_body) continue;
    double moved = 0;
    for (std::size_t k = 0; k < bucket.size(); ++k) {
      centres[k] = ToM(core::Apply(pose, bucket[k].centre_um));
      if (!last_carve.empty()) moved = std::max(moved, Norm(centres[k] - last_carve[k]));
    }
    if (last_carve.empty() || moved >= carve_step || i + 1 == trace.samples.size()) {
      for (std::size_t k = 0; k < bucket.size(); ++k) CarveSphere(centres[k], UmToM(bucket[k].radius_um));
      last_carve = centres;
    }
  }
}

}  // namespace tools::sim
