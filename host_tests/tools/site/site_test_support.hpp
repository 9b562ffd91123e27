// Test support for the site tools: temporary files, and reference
// geometry built independently of tools/site (from the documented
// parameters, with the mesh helper's brute-force triangle distance and
// winding number), so the map's guarantee is checked against something the
// generator did not compute.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tools/common/mesh.hpp"
#include "tools/common/vec3.hpp"

namespace site_test {

using tools::Vec3;
using tools::mesh::Triangle;

constexpr double kPi = 3.14159265358979323846;

// A fresh directory under the system temp dir, removed at the end.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("stickslip_site_") + (info ? info->name() : "x") + "_" + std::to_string(::getpid()) +
                       "_" + std::to_string(counter++);
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string dir() const { return path_.string(); }
  std::string Write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string WriteBytes(const std::string& name, const std::vector<std::uint8_t>& bytes) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

// The roll-pitch-yaw convention written out step by step (roll about x,
// then pitch about y, then yaw about z), independent of tools::Rot3, so the
// tests check the tools' rotation against it.
inline Vec3 ReferenceRotateRpy(const Vec3& v, const Vec3& rpy) {
  const double cr = std::cos(rpy.x), sr = std::sin(rpy.x);
  const double cp = std::cos(rpy.y), sp = std::sin(rpy.y);
  const double cy = std::cos(rpy.z), sy = std::sin(rpy.z);
  const Vec3 a{v.x, cr * v.y - sr * v.z, sr * v.y + cr * v.z};   // roll about x
  const Vec3 b{cp * a.x + sp * a.z, a.y, -sp * a.x + cp * a.z};  // pitch about y
  return {cy * b.x - sy * b.y, sy * b.x + cy * b.y, b.z};        // yaw about z
}

// World = R(rpy) * local + t, through the reference rotation.
struct RefPose {
  Vec3 rpy, t;
  Vec3 ToWorld(const Vec3& l) const { return ReferenceRotateRpy(l, rpy) + t; }
  Vec3 ToLocal(const Vec3& w) const {
    const Vec3 d = w - t;
    const Vec3 ex = ReferenceRotateRpy({1, 0, 0}, rpy), ey = ReferenceRotateRpy({0, 1, 0}, rpy),
               ez = ReferenceRotateRpy({0, 0, 1}, rpy);
    return {Dot(d, ex), Dot(d, ey), Dot(d, ez)};
  }
};

// Outward triangles of the box [lo, hi] (local), posed.
inline tools::mesh::Mesh BoxMesh(const Vec3& lo, const Vec3& hi, const RefPose& pose);
inline std::vector<Triangle> BoxTriangles(const Vec3& lo, const Vec3& hi, const RefPose& pose) {
  auto c = [&](int i) { return pose.ToWorld({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z}); };
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<Triangle> t;
  for (const auto& f : faces) {
    t.push_back({c(f[0]), c(f[1]), c(f[2])});
    t.push_back({c(f[0]), c(f[2]), c(f[3])});
  }
  return t;
}

inline tools::mesh::Mesh BoxMesh(const Vec3& lo, const Vec3& hi, const RefPose& pose) {
  tools::mesh::Mesh m;
  m.triangles = BoxTriangles(lo, hi, pose);
  return m;
}

// Exact distance to a closed triangle mesh, brute force.
inline double MeshDistance(const tools::mesh::Mesh& m, const Vec3& p) {
  if (tools::mesh::PointInsideClosedMesh(m, p)) return 0;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles) best = std::min(best, tools::mesh::PointTriangleDistance(p, t));
  return best;
}

inline tools::mesh::Mesh AsMesh(std::vector<Triangle> tris) {
  tools::mesh::Mesh m;
  m.triangles = std::move(tris);
  return m;
}

// Distance to a union of closed meshes.
inline double UnionDistance(const std::vector<tools::mesh::Mesh>& parts, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& part : parts) best = std::min(best, MeshDistance(part, p));
  return best;
}

inline double CylinderDistance(const RefPose& pose, double radius, double length, const Vec3& p) {
  const Vec3 l = pose.ToLocal(p);
  const double rho = std::sqrt(l.x * l.x + l.y * l.y);
  const double dr = std::max(0.0, rho - radius), dz = std::max(0.0, std::fabs(l.z) - length / 2);
  return std::sqrt(dr * dr + dz * dz);
}

// Wave stencil reference (docs/site-format.md): floor z = -depth + A sin(2 pi
// x / wl + phase) for x in [0, L], |y| <= w/2, solid down to -depth - A - t.
struct RefWave {
  RefPose pose;
  double length, width, depth, amplitude, wavelength, phase, thickness;
  double Floor(double x) const { return -depth + amplitude * std::sin(2 * kPi * x / wavelength + phase); }
  double Bottom() const { return -depth - amplitude - thickness; }
  bool Inside2d(double x, double z) const { return x >= 0 && x <= length && z >= Bottom() && z <= Floor(x); }
  // Distance in (x, z) to the curve, by dense sampling plus golden-section
  // refinement around the best samples.
  double CurveDistance(double x, double z) const {
    auto d2 = [&](double s) { return (s - x) * (s - x) + (Floor(s) - z) * (Floor(s) - z); };
    constexpr int n = 400;
    const double h = length / n;
    double samples[n + 1];
    for (int i = 0; i <= n; ++i) samples[i] = d2(i * h);
    double best = std::min(samples[0], samples[n]);
    // Refine every sampled local minimum (a basin is far wider than h).
    for (int i = 0; i <= n; ++i) {
      if ((i > 0 && samples[i - 1] < samples[i]) || (i < n && samples[i + 1] < samples[i])) continue;
      double a = std::max(0.0, (i - 1) * h), b = std::min(length, (i + 1) * h);
      const double g = (std::sqrt(5.0) - 1) / 2;
      for (int it = 0; it < 60; ++it) {
        const double m1 = b - g * (b - a), m2 = a + g * (b - a);
        if (d2(m1) < d2(m2))
          b = m2;
        else
          a = m1;
      }
      best = std::min({best, samples[i], d2(a), d2(b)});
    }
    return std::sqrt(best);
  }
  double Distance(const Vec3& p) const {
    const Vec3 l = pose.ToLocal(p);
    const double dy = std::max(0.0, std::fabs(l.y) - width / 2);
    double d2 = 0;
    if (!Inside2d(l.x, l.z)) {
      auto seg = [&](double ax, double az, double bx, double bz) {
        const double ex = bx - ax, ez = bz - az;
        const double tt = std::clamp(((l.x - ax) * ex + (l.z - az) * ez) / (ex * ex + ez * ez), 0.0, 1.0);
        return std::hypot(l.x - ax - tt * ex, l.z - az - tt * ez);
      };
      d2 = std::min({CurveDistance(l.x, l.z), seg(0, Bottom(), length, Bottom()), seg(0, Bottom(), 0, Floor(0)),
                     seg(length, Bottom(), length, Floor(length))});
    }
    return std::sqrt(d2 * d2 + dy * dy);
  }
};

// Closed non-convex test solid: an L-shaped prism, extruded along z.
inline std::vector<Triangle> LPrism(const Vec3& origin, double size, double height) {
  const double s = size, h = size / 2;
  const double poly[6][2] = {{0, 0}, {s, 0}, {s, h}, {h, h}, {h, s}, {0, s}};
  std::vector<Triangle> t;
  auto v = [&](int i, double z) { return origin + Vec3{poly[i][0], poly[i][1], z}; };
  // Caps as fans from vertex 3 (the reflex vertex sees the whole polygon).
  const int fan[4][2] = {{4, 5}, {5, 0}, {0, 1}, {1, 2}};
  for (const auto& f : fan) {
    t.push_back({v(3, height), v(f[0], height), v(f[1], height)});
    t.push_back({v(3, 0), v(f[1], 0), v(f[0], 0)});
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    t.push_back({v(i, 0), v(j, 0), v(j, height)});
    t.push_back({v(i, 0), v(j, height), v(i, height)});
  }
  return t;
}

}  // namespace site_test
