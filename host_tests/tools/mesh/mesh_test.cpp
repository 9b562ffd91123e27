// STL input, closedness, and the exact geometry queries of tools/common/mesh.
#include "tools/common/mesh.hpp"
#include "tools/common/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "tools/common/tool_error.hpp"

namespace tools::mesh {
namespace {

// Axis-aligned box with outward triangles.
Mesh BoxMesh(Vec3 lo, Vec3 hi) {
  const Vec3 v[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                     {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  const int f[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  Mesh m;
  m.source = "box";
  for (const auto& q : f) {
    m.triangles.push_back({v[q[0]], v[q[1]], v[q[2]]});
    m.triangles.push_back({v[q[0]], v[q[2]], v[q[3]]});
  }
  return m;
}

// A star-shaped polygon (counter-clockwise, seen from +z) extruded from z0
// to z1; the caps are fans about `kernel`. Closed and outward.
Mesh Extrude(const std::vector<Vec3>& poly, Vec3 kernel, double z0, double z1) {
  Mesh m;
  m.source = "extrusion";
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 a = poly[i], b = poly[(i + 1) % n];
    const Vec3 a0{a.x, a.y, z0}, b0{b.x, b.y, z0}, a1{a.x, a.y, z1}, b1{b.x, b.y, z1};
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
    m.triangles.push_back({Vec3{kernel.x, kernel.y, z1}, a1, b1});
    m.triangles.push_back({Vec3{kernel.x, kernel.y, z0}, b0, a0});
  }
  return m;
}

// An L-shaped prism: not convex, so inside tests must do more than check
// half-spaces.
Mesh LPrism() {
  return Extrude({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}}, {0.5, 0.5, 0}, -0.5, 0.5);
}

bool InL(const Vec3& p) {
  if (p.z < -0.5 || p.z > 0.5) return false;
  if (p.x < 0 || p.y < 0) return false;
  return (p.x <= 2 && p.y <= 1) || (p.x <= 1 && p.y <= 2);
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("stickslip_mesh_test_" + name)).string();
}

std::string WriteFile(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  const std::string path = TempPath(name);
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  return WriteFile(name, std::vector<std::uint8_t>(text.begin(), text.end()));
}

// The message of the ToolError that `f` throws ("" if none).
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const ToolError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

void ExpectSameTriangles(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.triangles.size(); ++i) {
    const Triangle& s = a.triangles[i];
    const Triangle& t = b.triangles[i];
    for (const auto& [u, v] : {std::pair{s.a, t.a}, std::pair{s.b, t.b}, std::pair{s.c, t.c}}) {
      EXPECT_EQ(u.x, v.x);
      EXPECT_EQ(u.y, v.y);
      EXPECT_EQ(u.z, v.z);
    }
  }
}

TEST(MeshStlTest, BinaryRoundTrip) {
  const Mesh box = BoxMesh({-1, -0.5, 0}, {2, 0.25, 3});  // float-exact coordinates
  const std::string path = WriteFile("box.stl", BinaryStl(box));
  const Mesh back = LoadStl(path);
  EXPECT_EQ(back.source, path);
  ExpectSameTriangles(box, back);
}

TEST(MeshStlTest, BinaryWhoseHeaderStartsWithSolidIsStillBinary) {
  std::vector<std::uint8_t> bytes = BinaryStl(BoxMesh({0, 0, 0}, {1, 1, 1}));
  std::memcpy(bytes.data(), "solid trap", 10);  // many exporters do this
  const Mesh back = ParseStl(bytes, "trap.stl");
  EXPECT_EQ(back.triangles.size(), 12u);
}

TEST(MeshStlTest, AsciiRoundTripIsExact) {
  Mesh box = BoxMesh({0.1, -0.3, 1.0 / 3.0}, {2.7, 0.9, 5.5});
  const std::string path = WriteFile("box_ascii.stl", AsciiStl(box, "part 1"));
  ExpectSameTriangles(box, LoadStl(path));
}

TEST(MeshStlTest, AsciiAcceptsUppercaseKeywordsAndSeveralSolids) {
  const std::string one =
      "SOLID a\n FACET NORMAL 0 0 1\n OUTER LOOP\n VERTEX 0 0 0\n VERTEX 1 0 0\n VERTEX 0 1 0\n ENDLOOP\n "
      "ENDFACET\nENDSOLID a\n";
  const std::string two = one + one;
  const Mesh m = ParseStl(std::vector<std::uint8_t>(two.begin(), two.end()), "two.stl");
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[1].b.x, 1.0);
}

TEST(MeshStlTest, ScaleConvertsUnits) {
  const std::string path = WriteFile("mm.stl", AsciiStl(BoxMesh({0, 0, 0}, {1000, 500, 250})));
  const Aabb b = Bounds(LoadStl(path, 0.001));
  EXPECT_DOUBLE_EQ(b.max.x, 1.0);
  EXPECT_DOUBLE_EQ(b.max.y, 0.5);
  EXPECT_DOUBLE_EQ(b.max.z, 0.25);
}

TEST(MeshStlTest, MissingFileNamesThePath) {
  const std::string path = TempPath("does_not_exist.stl");
  std::remove(path.c_str());
  const std::string msg = ErrorOf([&] { LoadStl(path); });
  EXPECT_CONTAINS(msg, path);
  EXPECT_CONTAINS(msg, "cannot open");
}

TEST(MeshStlTest, EmptyFileIsAnError) {
  const std::string path = WriteFile("empty.stl", std::string());
  const std::string msg = ErrorOf([&] { LoadStl(path); });
  EXPECT_CONTAINS(msg, path);
  EXPECT_CONTAINS(msg, "empty file");
}

TEST(MeshStlTest, TruncatedBinaryNamesTheTriangle) {
  std::vector<std::uint8_t> bytes = BinaryStl(BoxMesh({0, 0, 0}, {1, 1, 1}));
  bytes.resize(84 + 50 * 7 + 20);  // triangle 7 is cut
  const std::string path = WriteFile("cut.stl", bytes);
  const std::string msg = ErrorOf([&] { LoadStl(path); });
  EXPECT_CONTAINS(msg, path);
  EXPECT_CONTAINS(msg, "truncated binary STL");
  EXPECT_CONTAINS(msg, "triangle 7");
  EXPECT_CONTAINS(msg, "12 triangles");
}

TEST(MeshStlTest, ShorterThanHeaderIsTruncated) {
  std::vector<std::uint8_t> bytes = BinaryStl(BoxMesh({0, 0, 0}, {1, 1, 1}));
  bytes.resize(40);
  bytes[3] = 0;  // binary content
  const std::string msg = ErrorOf([&] { ParseStl(bytes, "short.stl"); });
  EXPECT_CONTAINS(msg, "short.stl");
  EXPECT_CONTAINS(msg, "84-byte header");
}

TEST(MeshStlTest, TrailingBytesAreMalformed) {
  std::vector<std::uint8_t> bytes = BinaryStl(BoxMesh({0, 0, 0}, {1, 1, 1}));
  bytes.push_back(0);
  bytes.push_back(0);
  const std::string msg = ErrorOf([&] { ParseStl(bytes, "long.stl"); });
  EXPECT_CONTAINS(msg, "malformed binary STL");
  EXPECT_CONTAINS(msg, "byte offset 684");
}

TEST(MeshStlTest, NonFiniteBinaryCoordinateNamesTheTriangle) {
  std::vector<std::uint8_t> bytes = BinaryStl(BoxMesh({0, 0, 0}, {1, 1, 1}));
  const float nan = std::nanf("");
  std::memcpy(bytes.data() + 84 + 50 * 3 + 12 + 4, &nan, 4);
  const std::string msg = ErrorOf([&] { ParseStl(bytes, "nan.stl"); });
  EXPECT_CONTAINS(msg, "triangle 3");
  EXPECT_CONTAINS(msg, "non-finite");
}

TEST(MeshStlTest, BinaryWithNoTrianglesIsAnError) {
  Mesh none;
  const std::string msg = ErrorOf([&] { ParseStl(BinaryStl(none), "none.stl"); });
  EXPECT_CONTAINS(msg, "no triangles");
}

TEST(MeshStlTest, MalformedAsciiNamesTheLine) {
  std::string text = AsciiStl(BoxMesh({0, 0, 0}, {1, 1, 1}));
  // Line 10 is the second facet's first vertex ("solid" is line 1, a facet is 7 lines).
  const std::size_t pos = text.find("vertex", text.find("facet", text.find("endfacet")));
  text.replace(pos, 6, "vertx");
  const std::string msg = ErrorOf([&] { ParseStl(std::vector<std::uint8_t>(text.begin(), text.end()), "bad.stl"); });
  EXPECT_CONTAINS(msg, "bad.stl: line 11");
  EXPECT_CONTAINS(msg, "expected \"vertex\", found \"vertx\"");
}

TEST(MeshStlTest, AsciiBadNumberNamesTheLine) {
  const std::string text = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0.5.5 0\n";
  const std::string msg = ErrorOf([&] { ParseStl(std::vector<std::uint8_t>(text.begin(), text.end()), "num.stl"); });
  EXPECT_CONTAINS(msg, "line 5");
  EXPECT_CONTAINS(msg, "expected a vertex coordinate, found \"0.5.5\"");
}

TEST(MeshStlTest, AsciiNonFiniteNumberIsAnError) {
  const std::string text = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\n";
  const std::string msg = ErrorOf([&] { ParseStl(std::vector<std::uint8_t>(text.begin(), text.end()), "nan.stl"); });
  EXPECT_CONTAINS(msg, "line 4");
  EXPECT_CONTAINS(msg, "non-finite");
}

TEST(MeshStlTest, TruncatedAsciiNamesTheLastLine) {
  std::string text = AsciiStl(BoxMesh({0, 0, 0}, {1, 1, 1}));
  text.resize(text.size() / 2);
  text.resize(text.rfind('\n') + 1);
  const std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  const std::string msg = ErrorOf([&] { ParseStl(std::vector<std::uint8_t>(text.begin(), text.end()), "half.stl"); });
  EXPECT_CONTAINS(msg, "truncated ASCII STL");
  EXPECT_CONTAINS(msg, "line " + std::to_string(lines + 1));
}

TEST(MeshStlTest, AsciiWithoutTrianglesIsAnError) {
  const std::string text = "solid nothing\nendsolid nothing\n";
  EXPECT_CONTAINS(ErrorOf([&] { ParseStl(std::vector<std::uint8_t>(text.begin(), text.end()), "e.stl"); }),
                  "no triangles");
}

TEST(MeshStlTest, TextThatIsNotStlIsMalformed) {
  const std::string text =
      "this is not an STL file but long enough to be mistaken for a binary header, "
      "if one were careless about it.\n";
  const std::string msg = ErrorOf([&] { ParseStl(std::vector<std::uint8_t>(text.begin(), text.end()), "t.stl"); });
  EXPECT_CONTAINS(msg, "line 1");
  EXPECT_CONTAINS(msg, "expected \"solid\"");
}

TEST(MeshClosedTest, BoxAndExtrusionAreClosed) {
  EXPECT_NO_THROW(RequireClosed(BoxMesh({0, 0, 0}, {1, 2, 3}), "box"));
  EXPECT_NO_THROW(RequireClosed(LPrism(), "L"));
  EXPECT_NEAR(SignedVolume(BoxMesh({0, 0, 0}, {1, 2, 3})), 6.0, 1e-12);
  EXPECT_NEAR(SignedVolume(LPrism()), 3.0, 1e-12);
}

TEST(MeshClosedTest, HoleIsReportedWithWhat) {
  Mesh m = BoxMesh({0, 0, 0}, {1, 1, 1});
  m.source = "part.stl";
  m.triangles.erase(m.triangles.begin() + 4);
  const std::string msg = ErrorOf([&] { RequireClosed(m, "links[4].geometry[0]"); });
  EXPECT_CONTAINS(msg, "part.stl: links[4].geometry[0]");
  EXPECT_CONTAINS(msg, "not closed");
}

TEST(MeshClosedTest, FlippedTriangleIsReported) {
  Mesh m = BoxMesh({0, 0, 0}, {1, 1, 1});
  std::swap(m.triangles[5].b, m.triangles[5].c);
  EXPECT_CONTAINS(ErrorOf([&] { RequireClosed(m, "m"); }), "same direction");
}

TEST(MeshClosedTest, RepeatedVertexIsReported) {
  Mesh m = BoxMesh({0, 0, 0}, {1, 1, 1});
  m.triangles[2].b = m.triangles[2].a;
  EXPECT_CONTAINS(ErrorOf([&] { RequireClosed(m, "m"); }), "repeats a vertex");
}

TEST(MeshClosedTest, EmptyMeshIsNotClosed) {
  EXPECT_CONTAINS(ErrorOf([&] { RequireClosed(Mesh{}, "m"); }), "no triangles");
}

// Independent reference: the projection onto the plane when it falls inside
// the triangle, else the nearest of the three segments.
double ReferenceDistance(const Vec3& p, const Triangle& t) {
  auto seg = [&](Vec3 a, Vec3 b) {
    const Vec3 ab = b - a;
    double s = Dot(p - a, ab) / Dot(ab, ab);
    s = std::clamp(s, 0.0, 1.0);
    return Norm(p - (a + ab * s));
  };
  double best = std::min({seg(t.a, t.b), seg(t.b, t.c), seg(t.c, t.a)});
  const Vec3 n = Normalized(Cross(t.b - t.a, t.c - t.a));
  const double h = Dot(p - t.a, n);
  const Vec3 q = p - n * h;
  const bool inside = Dot(Cross(t.b - t.a, q - t.a), n) >= 0 && Dot(Cross(t.c - t.b, q - t.b), n) >= 0 &&
                      Dot(Cross(t.a - t.c, q - t.c), n) >= 0;
  if (inside) best = std::min(best, std::fabs(h));
  return best;
}

TEST(MeshDistanceTest, PointTriangleMatchesReferenceAndSampling) {
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> u(-2, 2);
  std::uniform_real_distribution<double> w(0, 1);
  for (int trial = 0; trial < 3000; ++trial) {
    const Triangle t{{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}};
    const Vec3 p{u(rng) * 2, u(rng) * 2, u(rng) * 2};
    const double d = PointTriangleDistance(p, t);
    EXPECT_NEAR(d, ReferenceDistance(p, t), 1e-9) << "trial " << trial;
    // Brute force: no point of the triangle is nearer than the answer.
    for (int s = 0; s < 50; ++s) {
      double b1 = w(rng), b2 = w(rng);
      if (b1 + b2 > 1) {
        b1 = 1 - b1;
        b2 = 1 - b2;
      }
      const Vec3 q = t.a + (t.b - t.a) * b1 + (t.c - t.a) * b2;
      ASSERT_LE(d, Norm(p - q) + 1e-12);
    }
    // And the closest point is on the triangle's plane at that distance.
    EXPECT_NEAR(Norm(p - ClosestPointOnTriangle(p, t)), d, 1e-12);
  }
}

TEST(MeshDistanceTest, DegenerateTriangleIsItsSegment) {
  const Triangle t{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_NEAR(PointTriangleDistance({1, 1, 0}, t), 1.0, 1e-15);
  EXPECT_NEAR(PointTriangleDistance({3, 0, 0}, t), 1.0, 1e-15);
  const Triangle point{{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  EXPECT_NEAR(PointTriangleDistance({1, 1, 3}, point), 2.0, 1e-15);
}

TEST(MeshInsideTest, WindingNumberAndQueryOnNonConvexPrism) {
  const Mesh m = LPrism();
  const MeshQuery q(m);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 2.5);
  int inside = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 p{u(rng), u(rng), u(rng) - 1.0};
    const bool truth = InL(p);
    // Skip points within a hair of the surface, where either answer is right.
    double brute = 1e9;
    for (const Triangle& t : m.triangles) brute = std::min(brute, PointTriangleDistance(p, t));
    if (brute < 1e-9) continue;
    inside += truth;
    EXPECT_EQ(PointInsideClosedMesh(m, p), truth) << p.x << " " << p.y << " " << p.z;
    EXPECT_EQ(q.Inside(p), truth) << p.x << " " << p.y << " " << p.z;
    EXPECT_NEAR(q.SurfaceDistance(p), brute, 1e-12);
    EXPECT_NEAR(q.SignedDistance(p), truth ? -brute : brute, 1e-12);
    EXPECT_NEAR(q.SolidDistance(p), truth ? 0.0 : brute, 1e-12);
  }
  EXPECT_GT(inside, 200);  // the sample really tested both sides
}

TEST(MeshInsideTest, PointsNearEdgesAndVerticesAreClassified) {
  // Points just off the reflex edge of the L and off its corners: where a
  // face-normal sign test alone would fail.
  const Mesh m = LPrism();
  const MeshQuery q(m);
  const double e = 1e-4;
  const Vec3 probes[] = {{1 + e, 1 + e, 0},       {1 - e, 1 - e, 0},       {1 + e, 1 - e, 0.5 - e},
                         {2 + e, 1 + e, 0.5 + e}, {-e, -e, -0.5 - e},      {e, e, -0.5 + e},
                         {1 + e, 1 + e, 0.5 + e}, {1 - e, 1 + 2 * e, 0.3}, {2 - e, 1 - e, 0.5 - e}};
  for (const Vec3& p : probes) {
    EXPECT_EQ(q.Inside(p), InL(p)) << p.x << " " << p.y << " " << p.z;
    EXPECT_EQ(PointInsideClosedMesh(m, p), InL(p)) << p.x << " " << p.y << " " << p.z;
  }
}

// Overlapping shells in one mesh (a body, a limb through its side, a
// second limb inside the body): the winding number counts the shells around
// a point; inside is |w| >= 0.5. The truth is the boxes themselves.
TEST(MeshInsideTest, OverlappingShellsAreTheirUnion) {
  const Aabb boxes[] = {
      {{0, 0, 0}, {2, 1, 1}}, {{1.5, 0.25, 0.25}, {3, 0.75, 0.75}}, {{0.2, 0.2, 0.2}, {0.6, 0.6, 0.6}}};
  Mesh m;
  for (const Aabb& b : boxes) {
    for (const Triangle& t : BoxMesh(b.min, b.max).triangles) m.triangles.push_back(t);
  }
  ASSERT_NO_THROW(RequireClosed(m, "limbs"));
  const MeshQuery q(m);
  const WindingQuery w(m.triangles);
  auto in = [](const Aabb& b, const Vec3& p) {
    return p.x >= b.min.x && p.x <= b.max.x && p.y >= b.min.y && p.y <= b.max.y && p.z >= b.min.z && p.z <= b.max.z;
  };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> x(-0.5, 3.5), yz(-0.5, 1.5);
  int overlap = 0;
  for (int i = 0; i < 4000; ++i) {
    // Half the points on the boxes' grid planes, where rays meet edges.
    Vec3 p{x(rng), yz(rng), yz(rng)};
    if (i % 2 == 0) p = {std::round(p.x * 8) / 8, std::round(p.y * 8) / 8 + 1.0 / 16, std::round(p.z * 4) / 4};
    double brute = 1e9;
    for (const Triangle& t : m.triangles) brute = std::min(brute, PointTriangleDistance(p, t));
    if (brute < 1e-9) continue;
    int shells = 0;
    for (const Aabb& b : boxes) shells += in(b, p) ? 1 : 0;
    overlap += shells >= 2;
    EXPECT_EQ(w.Winding(p), shells) << p.x << " " << p.y << " " << p.z;
    EXPECT_NEAR(WindingNumber(m, p), shells, 1e-9) << p.x << " " << p.y << " " << p.z;
    EXPECT_EQ(q.Inside(p), shells > 0) << p.x << " " << p.y << " " << p.z;
    EXPECT_NEAR(q.SignedDistance(p), shells > 0 ? -brute : brute, 1e-12) << p.x << " " << p.y << " " << p.z;
  }
  EXPECT_GT(overlap, 30);
}

// Rays from points exactly on the planes, edges' lines and vertices'
// axes of a grid-aligned mesh still count right (or fall back to the
// solid-angle sum), and a point on the surface never crashes.
TEST(MeshInsideTest, WindingQueryOnGridAlignedPoints) {
  const Mesh m = BoxMesh({0, 0, 0}, {1, 1, 1});
  const WindingQuery w(m.triangles);
  for (int i = -2; i <= 6; ++i)
    for (int j = -2; j <= 6; ++j)
      for (int k = -2; k <= 6; ++k) {
        const Vec3 p{i * 0.25, j * 0.25, k * 0.25};
        const bool on_surface = i >= 0 && i <= 4 && j >= 0 && j <= 4 && k >= 0 && k <= 4 &&
                                (i == 0 || i == 4 || j == 0 || j == 4 || k == 0 || k == 4);
        if (on_surface) {
          (void)w.Winding(p);
          continue;
        }
        const bool inside = i > 0 && i < 4 && j > 0 && j < 4 && k > 0 && k < 4;
        EXPECT_EQ(w.Winding(p), inside ? 1.0 : 0.0) << p.x << " " << p.y << " " << p.z;
      }
}

// Inside out, a shell winds -1 around its inside: still solid.
TEST(MeshInsideTest, InvertedShellIsSolid) {
  Mesh m = BoxMesh({0, 0, 0}, {1, 1, 1});
  for (Triangle& t : m.triangles) std::swap(t.b, t.c);
  const WindingQuery w(m.triangles);
  EXPECT_EQ(w.Winding({0.5, 0.5, 0.5}), -1.0);
  EXPECT_TRUE(w.Inside({0.5, 0.5, 0.5}));
  EXPECT_FALSE(w.Inside({1.5, 0.5, 0.5}));
  EXPECT_TRUE(PointInsideClosedMesh(m, {0.5, 0.5, 0.5}));
}

TEST(MeshTransformTest, RpyConventionAndTransformedMesh) {
  const double h = std::acos(0.0);  // 90 degrees
  auto near = [](Vec3 a, Vec3 b) { return Norm(a - b) < 1e-12; };
  EXPECT_TRUE(near(Rot3::FromRpy({0, 0, h}).Apply({1, 0, 0}), {0, 1, 0}));   // yaw: x -> y
  EXPECT_TRUE(near(Rot3::FromRpy({0, h, 0}).Apply({1, 0, 0}), {0, 0, -1}));  // pitch: x -> -z
  EXPECT_TRUE(near(Rot3::FromRpy({h, 0, 0}).Apply({0, 1, 0}), {0, 0, 1}));   // roll: y -> z
  // Roll first, then pitch, then yaw.
  EXPECT_TRUE(near(Rot3::FromRpy({h, 0, h}).Apply({0, 1, 0}), {0, 0, 1}));
  EXPECT_TRUE(near(Rot3::FromRpy({0, h, h}).Apply({0, 0, 1}), {0, 1, 0}));

  const Mesh box = BoxMesh({0, 0, 0}, {2, 1, 1});
  const Mesh moved = Transformed(box, {0, 0, h}, {10, 0, 0});
  const Aabb b = Bounds(moved);
  EXPECT_NEAR(b.min.x, 9, 1e-12);
  EXPECT_NEAR(b.max.x, 10, 1e-12);
  EXPECT_NEAR(b.max.y, 2, 1e-12);
  EXPECT_NEAR(SignedVolume(moved), 2.0, 1e-12);  // still outward
  EXPECT_NO_THROW(RequireClosed(moved, "moved"));
}

}  // namespace
}  // namespace tools::mesh
