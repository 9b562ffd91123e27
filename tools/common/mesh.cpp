#include "tools/common/mesh.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>

#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::mesh {
namespace {

constexpr std::size_t kBinaryHeaderBytes = 84;
constexpr std::size_t kBinaryTriangleBytes = 50;

std::uint32_t ReadU32Le(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 24);
}

float ReadF32Le(const std::uint8_t* p) {
  const std::uint32_t bits = ReadU32Le(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

void PutU32Le(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

void PutF32Le(std::uint8_t* p, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  PutU32Le(p, bits);
}

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string FormatPoint(const Vec3& v) {
  // Appended, not chained operator+: gcc 12's -Wrestrict misfires on the
  // inlined temporaries of the chained form in optimised builds.
  std::string s = "(";
  s += Fmt(v.x);
  s += ", ";
  s += Fmt(v.y);
  s += ", ";
  s += Fmt(v.z);
  s += ")";
  return s;
}

bool InRange(const Vec3& v) {
  return std::fabs(v.x) <= kMaxVertexCoordM && std::fabs(v.y) <= kMaxVertexCoordM && std::fabs(v.z) <= kMaxVertexCoordM;
}

std::string OutOfRange(double scale) {
  return (scale == 1.0 ? std::string() : " (times scale " + Fmt(scale) + ")") + " is out of range: expected every " +
         "coordinate within ±" + Fmt(kMaxVertexCoordM) + " m";
}

bool StartsWithSolid(const std::vector<std::uint8_t>& bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(bytes[i])) ++i;
  const char* kw = "solid";
  for (std::size_t k = 0; k < 5; ++k, ++i) {
    if (i >= bytes.size() || std::tolower(bytes[i]) != kw[k]) return false;
  }
  return i >= bytes.size() || std::isspace(bytes[i]);
}

// Text has no NUL or other control bytes apart from whitespace.
bool LooksLikeText(const std::vector<std::uint8_t>& bytes) {
  for (std::uint8_t c : bytes) {
    if (c == 0 || (c < 32 && !std::isspace(c)) || c == 127) return false;
  }
  return true;
}

Mesh ParseBinary(const std::vector<std::uint8_t>& bytes, const std::string& source, double scale) {
  const std::uint32_t n = ReadU32Le(bytes.data() + 80);
  const std::uint64_t expected = kBinaryHeaderBytes + std::uint64_t{n} * kBinaryTriangleBytes;
  if (bytes.size() < expected) {
    const std::uint64_t complete = (bytes.size() - kBinaryHeaderBytes) / kBinaryTriangleBytes;
    throw ToolError(source,
                    "triangle " + std::to_string(complete) + " (byte offset " +
                        std::to_string(kBinaryHeaderBytes + complete * kBinaryTriangleBytes) + ")",
                    "truncated binary STL: the header declares " + std::to_string(n) + " triangles (" +
                        std::to_string(expected) + " bytes) but the file has " + std::to_string(bytes.size()) +
                        " bytes");
  }
  if (bytes.size() > expected) {
    throw ToolError(source, "byte offset " + std::to_string(expected),
                    "malformed binary STL: the header declares " + std::to_string(n) + " triangles (" +
                        std::to_string(expected) + " bytes) but the file has " + std::to_string(bytes.size()) +
                        " bytes");
  }
  if (n == 0) throw ToolError(source, "", "binary STL contains no triangles");
  Mesh m;
  m.source = source;
  m.triangles.reserve(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::size_t off = kBinaryHeaderBytes + std::size_t{t} * kBinaryTriangleBytes;
    const std::uint8_t* rec = bytes.data() + off + 12;  // skip the stored normal
    Vec3 v[3];
    for (int k = 0; k < 3; ++k) {
      const float x = ReadF32Le(rec + 12 * k), y = ReadF32Le(rec + 12 * k + 4), z = ReadF32Le(rec + 12 * k + 8);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        throw ToolError(source, "triangle " + std::to_string(t) + " (byte offset " + std::to_string(off) + ")",
                        "non-finite vertex coordinate");
      }
      v[k] = Vec3{x * scale, y * scale, z * scale};
      if (!InRange(v[k])) {
        throw ToolError(source, "triangle " + std::to_string(t) + " (byte offset " + std::to_string(off) + ")",
                        "vertex " + FormatPoint(Vec3{x, y, z}) + OutOfRange(scale));
      }
    }
    m.triangles.push_back({v[0], v[1], v[2]});
  }
  return m;
}

// Whitespace tokens with their line numbers.
class AsciiTokens {
 public:
  AsciiTokens(const std::vector<std::uint8_t>& bytes, const std::string& source) : bytes_(bytes), source_(source) {}

  bool AtEnd() {
    SkipSpace();
    return pos_ >= bytes_.size();
  }
  std::size_t line() const { return line_; }

  std::string Next(const char* expecting) {
    SkipSpace();
    if (pos_ >= bytes_.size()) {
      throw ToolError(source_, "line " + std::to_string(line_),
                      std::string("truncated ASCII STL: unexpected end of file, expected ") + expecting);
    }
    token_line_ = line_;
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && !std::isspace(bytes_[pos_])) ++pos_;
    return std::string(bytes_.begin() + static_cast<std::ptrdiff_t>(start),
                       bytes_.begin() + static_cast<std::ptrdiff_t>(pos_));
  }

  void Expect(const char* keyword) {
    const std::string t = Next((std::string("\"") + keyword + "\"").c_str());
    if (!EqualsNoCase(t, keyword)) Fail(std::string("expected \"") + keyword + "\", found \"" + Clip(t) + "\"");
  }

  double Number(const char* what) {
    const std::string t = Next(what);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0') Fail(std::string("expected ") + what + ", found \"" + Clip(t) + "\"");
    if (!std::isfinite(v)) Fail(std::string("non-finite ") + what + " \"" + Clip(t) + "\"");
    return v;
  }

  void SkipRestOfLine() {
    while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
  }

  [[noreturn]] void Fail(const std::string& message) const {
    throw ToolError(source_, "line " + std::to_string(token_line_), "malformed ASCII STL: " + message);
  }

  static bool EqualsNoCase(const std::string& a, const char* b) {
    const std::size_t n = std::strlen(b);
    if (a.size() != n) return false;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::tolower(static_cast<unsigned char>(a[i])) != b[i]) return false;
    }
    return true;
  }

 private:
  static std::string Clip(const std::string& s) { return s.size() > 32 ? s.substr(0, 32) + "..." : s; }

  void SkipSpace() {
    while (pos_ < bytes_.size() && std::isspace(bytes_[pos_])) {
      if (bytes_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  const std::vector<std::uint8_t>& bytes_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t token_line_ = 1;
};

Mesh ParseAscii(const std::vector<std::uint8_t>& bytes, const std::string& source, double scale) {
  Mesh m;
  m.source = source;
  AsciiTokens tok(bytes, source);
  // One or more "solid ... endsolid" blocks; some exporters write several.
  while (!tok.AtEnd()) {
    tok.Expect("solid");
    tok.SkipRestOfLine();  // the solid's name
    while (true) {
      const std::string t = tok.Next("\"facet\" or \"endsolid\"");
      if (AsciiTokens::EqualsNoCase(t, "endsolid")) {
        tok.SkipRestOfLine();
        break;
      }
      if (!AsciiTokens::EqualsNoCase(t, "facet")) tok.Fail("expected \"facet\" or \"endsolid\", found \"" + t + "\"");
      tok.Expect("normal");
      for (int k = 0; k < 3; ++k) (void)tok.Number("a normal component");
      tok.Expect("outer");
      tok.Expect("loop");
      Vec3 v[3];
      for (int k = 0; k < 3; ++k) {
        tok.Expect("vertex");
        const double x = tok.Number("a vertex coordinate");
        const double y = tok.Number("a vertex coordinate");
        const double z = tok.Number("a vertex coordinate");
        v[k] = Vec3{x * scale, y * scale, z * scale};
        if (!InRange(v[k])) tok.Fail("vertex " + FormatPoint(Vec3{x, y, z}) + OutOfRange(scale));
      }
      tok.Expect("endloop");
      tok.Expect("endfacet");
      m.triangles.push_back({v[0], v[1], v[2]});
    }
  }
  if (m.triangles.empty()) throw ToolError(source, "", "ASCII STL contains no triangles");
  return m;
}

// Exact-coordinate vertex welding for the closedness check.
struct Welded {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> tris;
};

Welded Weld(const std::vector<Triangle>& triangles) {
  Welded w;
  std::map<std::tuple<double, double, double>, std::uint32_t> index;
  auto id = [&](const Vec3& v) {
    const auto key = std::make_tuple(v.x, v.y, v.z);
    const auto it = index.find(key);
    if (it != index.end()) return it->second;
    const auto i = static_cast<std::uint32_t>(w.vertices.size());
    index.emplace(key, i);
    w.vertices.push_back(v);
    return i;
  };
  w.tris.reserve(triangles.size());
  for (const Triangle& t : triangles) w.tris.push_back({id(t.a), id(t.b), id(t.c)});
  return w;
}

enum Feature : int { kVertA = 0, kVertB, kVertC, kEdgeAb, kEdgeBc, kEdgeCa, kFace };

Vec3 ClosestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b, double& t_out) {
  const Vec3 ab = b - a;
  const double l2 = Dot(ab, ab);
  double t = l2 > 0 ? Dot(p - a, ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  t_out = t;
  return a + ab * t;
}

// Ericson, Real-Time Collision Detection §5.1.5, with the Voronoi region of
// the answer.
Vec3 ClosestWithFeature(const Vec3& p, const Triangle& tri, int& feature) {
  const Vec3 a = tri.a, b = tri.b, c = tri.c;
  const Vec3 ab = b - a, ac = c - a;
  const Vec3 n = Cross(ab, ac);
  const double n2 = Dot(n, n);
  const double scale2 = Dot(ab, ab) * Dot(ac, ac);
  if (!(n2 > 1e-24 * scale2) || n2 == 0) {
    // Degenerate: the nearest of the three edges.
    double t0, t1, t2;
    const Vec3 q0 = ClosestOnSegment(p, a, b, t0);
    const Vec3 q1 = ClosestOnSegment(p, b, c, t1);
    const Vec3 q2 = ClosestOnSegment(p, c, a, t2);
    const double d0 = Dot(p - q0, p - q0), d1 = Dot(p - q1, p - q1), d2 = Dot(p - q2, p - q2);
    if (d0 <= d1 && d0 <= d2) {
      feature = t0 <= 0 ? kVertA : t0 >= 1 ? kVertB : kEdgeAb;
      return q0;
    }
    if (d1 <= d2) {
      feature = t1 <= 0 ? kVertB : t1 >= 1 ? kVertC : kEdgeBc;
      return q1;
    }
    feature = t2 <= 0 ? kVertC : t2 >= 1 ? kVertA : kEdgeCa;
    return q2;
  }
  const Vec3 ap = p - a;
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    feature = kVertA;
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    feature = kVertB;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    feature = kEdgeAb;
    return a + ab * (d1 / (d1 - d3));
  }
  const Vec3 cp = p - c;
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    feature = kVertC;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    feature = kEdgeCa;
    return a + ac * (d2 / (d2 - d6));
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    feature = kEdgeBc;
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denom = 1.0 / (va + vb + vc);
  feature = kFace;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double BoxDistance2(const Aabb& b, const Vec3& p) {
  const double dx = std::max({b.min.x - p.x, 0.0, p.x - b.max.x});
  const double dy = std::max({b.min.y - p.y, 0.0, p.y - b.max.y});
  const double dz = std::max({b.min.z - p.z, 0.0, p.z - b.max.z});
  return dx * dx + dy * dy + dz * dz;
}

void Grow(Aabb& box, const Vec3& v) {
  box.min = {std::min(box.min.x, v.x), std::min(box.min.y, v.y), std::min(box.min.z, v.z)};
  box.max = {std::max(box.max.x, v.x), std::max(box.max.y, v.y), std::max(box.max.z, v.z)};
}

Aabb EmptyBox() {
  const double inf = std::numeric_limits<double>::infinity();
  return {{inf, inf, inf}, {-inf, -inf, -inf}};
}

double Axis(const Vec3& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

}  // namespace

Mesh ParseStl(const std::vector<std::uint8_t>& bytes, const std::string& source, double scale) {
  if (!(scale > 0) || !std::isfinite(scale))
    throw ToolError(source, "", "STL scale must be positive, found " + Fmt(scale));
  if (bytes.empty()) throw ToolError(source, "", "empty file: expected a binary or ASCII STL");
  if (bytes.size() >= kBinaryHeaderBytes) {
    const std::uint64_t n = ReadU32Le(bytes.data() + 80);
    if (kBinaryHeaderBytes + n * kBinaryTriangleBytes == bytes.size()) return ParseBinary(bytes, source, scale);
  }
  // Many binary writers start the header with "solid" too: text is ASCII
  // only if it really is text.
  const bool text = LooksLikeText(bytes);
  if (StartsWithSolid(bytes) && text) return ParseAscii(bytes, source, scale);
  if (bytes.size() < kBinaryHeaderBytes) {
    if (text) {
      throw ToolError(source, "line 1",
                      "malformed ASCII STL: expected \"solid\" at the start (and the file is too short, " +
                          std::to_string(bytes.size()) + " bytes, to be a binary STL with its 84-byte header)");
    }
    throw ToolError(
        source, "byte offset " + std::to_string(bytes.size()),
        "truncated binary STL: " + std::to_string(bytes.size()) + " bytes, shorter than the 84-byte header");
  }
  if (text) {
    throw ToolError(source, "line 1", "malformed ASCII STL: expected \"solid\" at the start of the file");
  }
  return ParseBinary(bytes, source, scale);  // reports the size mismatch
}

Mesh LoadStl(const std::string& path, double scale) { return ParseStl(ReadBinaryFile(path), path, scale); }

std::vector<std::uint8_t> BinaryStl(const Mesh& mesh, const std::string& header) {
  std::vector<std::uint8_t> out(kBinaryHeaderBytes + mesh.triangles.size() * kBinaryTriangleBytes, 0);
  // The header must not look like an ASCII file's start.
  std::string h = header;
  if (h.rfind("solid", 0) == 0) h = "binary " + h;
  std::memcpy(out.data(), h.data(), std::min<std::size_t>(h.size(), 80));
  PutU32Le(out.data() + 80, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Triangle& t = mesh.triangles[i];
    std::uint8_t* rec = out.data() + kBinaryHeaderBytes + i * kBinaryTriangleBytes;
    const Vec3 n = Normalized(Cross(t.b - t.a, t.c - t.a));
    const Vec3 v[4] = {n, t.a, t.b, t.c};
    for (int k = 0; k < 4; ++k) {
      PutF32Le(rec + 12 * k, v[k].x);
      PutF32Le(rec + 12 * k + 4, v[k].y);
      PutF32Le(rec + 12 * k + 8, v[k].z);
    }
  }
  return out;
}

std::string AsciiStl(const Mesh& mesh, const std::string& name) {
  std::ostringstream s;
  s << "solid " << name << "\n";
  for (const Triangle& t : mesh.triangles) {
    const Vec3 n = Normalized(Cross(t.b - t.a, t.c - t.a));
    s << "  facet normal " << Fmt(n.x) << " " << Fmt(n.y) << " " << Fmt(n.z) << "\n    outer loop\n";
    for (const Vec3& v : {t.a, t.b, t.c})
      s << "      vertex " << Fmt(v.x) << " " << Fmt(v.y) << " " << Fmt(v.z) << "\n";
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid " << name << "\n";
  return s.str();
}

void RequireClosed(const Mesh& mesh, const std::string& what) {
  if (mesh.triangles.empty()) throw ToolError(mesh.source, what, "mesh has no triangles; a closed solid is required");
  const Welded w = Weld(mesh.triangles);
  // Directed edge -> the triangle that uses it. Each must appear once, and
  // its reverse once: two triangles per edge, oppositely oriented.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> edges;
  for (std::size_t t = 0; t < w.tris.size(); ++t) {
    const auto& v = w.tris[t];
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) {
      throw ToolError(mesh.source, what,
                      "triangle " + std::to_string(t) + " repeats a vertex " +
                          FormatPoint(w.vertices[v[0] == v[1] || v[0] == v[2] ? v[0] : v[1]]) +
                          "; a closed solid needs proper triangles");
    }
    for (std::size_t k = 0; k < 3; ++k) {
      const auto e = std::make_pair(v[k], v[(k + 1) % 3]);
      const auto [it, fresh] = edges.emplace(e, t);
      if (!fresh) {
        throw ToolError(mesh.source, what,
                        "mesh is not a consistently oriented closed solid: triangles " + std::to_string(it->second) +
                            " and " + std::to_string(t) + " both use the edge " + FormatPoint(w.vertices[e.first]) +
                            " -> " + FormatPoint(w.vertices[e.second]) + " in the same direction");
      }
    }
  }
  for (const auto& [e, t] : edges) {
    if (edges.find({e.second, e.first}) == edges.end()) {
      throw ToolError(mesh.source, what,
                      "mesh is not closed: the edge " + FormatPoint(w.vertices[e.first]) + " -> " +
                          FormatPoint(w.vertices[e.second]) + " of triangle " + std::to_string(t) +
                          " has no neighbouring triangle (a hole or a crack)");
    }
  }
}

double SignedVolume(const Mesh& mesh) {
  double v = 0;
  for (const Triangle& t : mesh.triangles) v += Dot(t.a, Cross(t.b, t.c));
  return v / 6.0;
}

Aabb Bounds(const Mesh& mesh) {
  if (mesh.triangles.empty()) return {};
  Aabb box = EmptyBox();
  for (const Triangle& t : mesh.triangles) {
    Grow(box, t.a);
    Grow(box, t.b);
    Grow(box, t.c);
  }
  return box;
}

Vec3 ClosestPointOnTriangle(const Vec3& p, const Triangle& t) {
  int feature = 0;
  return ClosestWithFeature(p, t, feature);
}

double PointTriangleDistance(const Vec3& p, const Triangle& t) { return Norm(p - ClosestPointOnTriangle(p, t)); }

double WindingNumber(const std::vector<Triangle>& triangles, const Vec3& p) {
  // Van Oosterom & Strackee: the solid angle of each triangle seen from p.
  double total = 0;
  for (const Triangle& t : triangles) {
    const Vec3 a = t.a - p, b = t.b - p, c = t.c - p;
    const double la = Norm(a), lb = Norm(b), lc = Norm(c);
    const double num = Dot(a, Cross(b, c));
    const double den = la * lb * lc + Dot(a, b) * lc + Dot(b, c) * la + Dot(c, a) * lb;
    total += 2.0 * std::atan2(num, den);
  }
  return total / (4.0 * std::numbers::pi);
}

double WindingNumber(const Mesh& mesh, const Vec3& p) { return WindingNumber(mesh.triangles, p); }

bool PointInsideClosedMesh(const Mesh& mesh, const Vec3& p) { return std::fabs(WindingNumber(mesh, p)) >= 0.5; }

Vec3 RotateRpy(const Vec3& v, const Vec3& rpy) {
  const double cr = std::cos(rpy.x), sr = std::sin(rpy.x);
  const double cp = std::cos(rpy.y), sp = std::sin(rpy.y);
  const double cy = std::cos(rpy.z), sy = std::sin(rpy.z);
  const Vec3 a{v.x, cr * v.y - sr * v.z, sr * v.y + cr * v.z};   // roll about x
  const Vec3 b{cp * a.x + sp * a.z, a.y, -sp * a.x + cp * a.z};  // pitch about y
  return {cy * b.x - sy * b.y, sy * b.x + cy * b.y, b.z};        // yaw about z
}

Mesh Transformed(const Mesh& mesh, const Vec3& rpy_rad, const Vec3& translation_m) {
  Mesh out;
  out.source = mesh.source;
  out.triangles.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) {
    out.triangles.push_back({RotateRpy(t.a, rpy_rad) + translation_m, RotateRpy(t.b, rpy_rad) + translation_m,
                             RotateRpy(t.c, rpy_rad) + translation_m});
  }
  return out;
}

// ---- WindingQuery ----

namespace {

double MaxAbs(const Vec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

// +1 or -1 when x's sign is certain given |rounding error| <= bound, else 0.
int CertainSign(double x, double bound) { return x > bound ? 1 : (x < -bound ? -1 : 0); }

// A rounding-error bound for d . (a x b) with |d_i| <= 1, every product
// and sum rounded once (18 eps |a|max |b|max, doubled for margin); the same
// for the triple product a . (b x c).
constexpr double kTripleErr = 32 * std::numeric_limits<double>::epsilon();

// Generic ray directions: every component well away from 0 (for the slab
// test) and no simple ratios, so rays from grid points do not run along
// faces or through vertices of grid-aligned meshes.
constexpr Vec3 kRayDirs[] = {{0.5377, 0.8343, -0.1219},   {-0.6611, 0.2513, 0.7069}, {0.3149, -0.5839, 0.7483},
                             {-0.2297, -0.7341, -0.6389}, {0.7933, -0.1701, 0.5845}, {-0.4457, 0.6217, -0.6443},
                             {0.1361, 0.9173, 0.3742},    {-0.8707, -0.3567, 0.3383}};

}  // namespace

WindingQuery::WindingQuery(std::vector<Triangle> triangles) : triangles_(std::move(triangles)) {
  if (triangles_.empty()) return;
  std::vector<Vec3> centroids(triangles_.size());
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    const Triangle& t = triangles_[i];
    centroids[i] = (t.a + t.b + t.c) * (1.0 / 3.0);
  }
  nodes_.reserve(triangles_.size());
  Build(0, static_cast<std::uint32_t>(triangles_.size()), centroids);
}

std::uint32_t WindingQuery::Build(std::uint32_t begin, std::uint32_t end, std::vector<Vec3>& centroids) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  Aabb box = EmptyBox(), cbox = EmptyBox();
  for (std::uint32_t i = begin; i < end; ++i) {
    Grow(box, triangles_[i].a);
    Grow(box, triangles_[i].b);
    Grow(box, triangles_[i].c);
    Grow(cbox, centroids[i]);
  }
  // Far above the slab test's rounding, far below any geometry that matters.
  const double margin = 1e-9 * (1 + std::max(MaxAbs(box.min), MaxAbs(box.max)));
  nodes_[index].box = {box.min - Vec3{margin, margin, margin}, box.max + Vec3{margin, margin, margin}};
  constexpr std::uint32_t kLeafSize = 4;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  const Vec3 ext = cbox.max - cbox.min;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::vector<std::uint32_t> order(end - begin);
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = begin + i;
  std::nth_element(order.begin(), order.begin() + (mid - begin), order.end(), [&](std::uint32_t l, std::uint32_t r) {
    return Axis(centroids[l], axis) < Axis(centroids[r], axis);
  });
  std::vector<Triangle> tris(order.size());
  std::vector<Vec3> cents(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    tris[i] = triangles_[order[i]];
    cents[i] = centroids[order[i]];
  }
  std::copy(tris.begin(), tris.end(), triangles_.begin() + begin);
  std::copy(cents.begin(), cents.end(), centroids.begin() + begin);
  Build(begin, mid, centroids);
  nodes_[index].first = Build(mid, end, centroids);
  nodes_[index].count = 0;
  return index;
}

bool WindingQuery::CastRay(const Vec3& p, const Vec3& dir, int& winding) const {
  // The line p + s dir crosses triangle abc iff the three edge functions
  // dir . (A x B) (A = a - p, ...) share one sign sigma; the crossing is on
  // the ray (s > 0) iff the tetrahedron volume A . (B x C) has that sign
  // too, and it leaves an outward face (+1) or enters one (-1) as sigma
  // says. For a closed mesh the sum is the winding number at p.
  winding = 0;
  const double inv[3] = {1 / dir.x, 1 / dir.y, 1 / dir.z};
  const double pc[3] = {p.x, p.y, p.z};
  const double slack = 1e-9 * (1 + MaxAbs(p));
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const double lo[3] = {node.box.min.x, node.box.min.y, node.box.min.z};
    const double hi[3] = {node.box.max.x, node.box.max.y, node.box.max.z};
    double s0 = 0, s1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      double ta = (lo[a] - pc[a]) * inv[a], tb = (hi[a] - pc[a]) * inv[a];
      if (ta > tb) std::swap(ta, tb);
      s0 = std::max(s0, ta);
      s1 = std::min(s1, tb);
    }
    if (s0 > s1 + slack) continue;
    if (node.count == 0) {
      if (top + 2 > 128) return false;  // depth is ~log2(n); never reached
      stack[top++] = node.first;
      stack[top++] = static_cast<std::uint32_t>(&node - nodes_.data()) + 1;
      continue;
    }
    for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
      const Triangle& t = triangles_[i];
      const Vec3 a = t.a - p, b = t.b - p, c = t.c - p;
      const double ma = MaxAbs(a), mb = MaxAbs(b), mc = MaxAbs(c);
      const int s_ab = CertainSign(Dot(dir, Cross(a, b)), kTripleErr * ma * mb);
      const int s_bc = CertainSign(Dot(dir, Cross(b, c)), kTripleErr * mb * mc);
      const int s_ca = CertainSign(Dot(dir, Cross(c, a)), kTripleErr * mc * ma);
      // Two certain, opposite signs: the line misses, whatever the third.
      if (s_ab * s_bc < 0 || s_bc * s_ca < 0 || s_ca * s_ab < 0) continue;
      if (s_ab == 0 || s_bc == 0 || s_ca == 0) return false;  // too near an edge or vertex
      const int side = CertainSign(Dot(a, Cross(b, c)), kTripleErr * ma * mb * mc);
      if (side == 0) return false;  // p (nearly) on this triangle
      if (side == s_ab) winding += s_ab;
    }
  }
  return true;
}

double WindingQuery::Winding(const Vec3& p) const {
  if (triangles_.empty()) return 0;
  for (const Vec3& dir : kRayDirs) {
    int w = 0;
    if (CastRay(p, dir, w)) return w;
  }
  // Every ray grazed an edge or p lies on the surface: sum solid angles.
  return WindingNumber(triangles_, p);
}

bool WindingQuery::Inside(const Vec3& p) const { return std::fabs(Winding(p)) >= 0.5; }

// ---- MeshQuery ----

MeshQuery::MeshQuery(const Mesh& mesh) : triangles_(mesh.triangles), winding_(mesh.triangles) {
  const std::size_t n = triangles_.size();
  bounds_ = Bounds(mesh);
  if (n == 0) return;

  order_.resize(n);
  std::vector<Vec3> centroids(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    order_[i] = i;
    const Triangle& t = triangles_[i];
    centroids[i] = (t.a + t.b + t.c) * (1.0 / 3.0);
  }
  nodes_.reserve(2 * n / 2 + 1);
  Build(0, static_cast<std::uint32_t>(n), centroids);
}

std::uint32_t MeshQuery::Build(std::uint32_t first, std::uint32_t count, std::vector<Vec3>& centroids) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  Aabb box = EmptyBox();
  Aabb cbox = EmptyBox();
  for (std::uint32_t i = first; i < first + count; ++i) {
    const Triangle& t = triangles_[order_[i]];
    Grow(box, t.a);
    Grow(box, t.b);
    Grow(box, t.c);
    Grow(cbox, centroids[order_[i]]);
  }
  nodes_[index].box = box;
  constexpr std::uint32_t kLeafSize = 4;
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  const Vec3 ext = cbox.max - cbox.min;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
  const std::uint32_t half = count / 2;
  std::nth_element(
      order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
      [&](std::uint32_t a, std::uint32_t b) { return Axis(centroids[a], axis) < Axis(centroids[b], axis); });
  const std::uint32_t left = Build(first, half, centroids);
  const std::uint32_t right = Build(first + half, count - half, centroids);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

MeshQuery::Hit MeshQuery::Closest(const Vec3& p) const {
  Hit best{std::numeric_limits<double>::infinity(), 0, kFace, {}};
  if (nodes_.empty()) return best;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (BoxDistance2(node.box, p) >= best.d2) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        int feature = kFace;
        const Vec3 q = ClosestWithFeature(p, triangles_[order_[i]], feature);
        const double d2 = Dot(p - q, p - q);
        if (d2 < best.d2) best = {d2, order_[i], feature, q};
      }
      continue;
    }
    // Nearer child last, so it is popped first.
    const double dl = BoxDistance2(nodes_[node.left].box, p);
    const double dr = BoxDistance2(nodes_[node.right].box, p);
    if (top + 2 > 128) continue;  // depth is ~2 log2(n); never reached
    if (dl < dr) {
      stack[top++] = node.right;
      stack[top++] = node.left;
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return best;
}

double MeshQuery::SurfaceDistance(const Vec3& p) const { return std::sqrt(Closest(p).d2); }

double MeshQuery::SignedDistance(const Vec3& p) const {
  const Hit h = Closest(p);
  if (!std::isfinite(h.d2)) return std::numeric_limits<double>::infinity();
  const double d = std::sqrt(h.d2);
  if (d == 0) return 0;
  return winding_.Inside(p) ? -d : d;
}

double MeshQuery::SolidDistance(const Vec3& p) const { return std::max(0.0, SignedDistance(p)); }

bool MeshQuery::Inside(const Vec3& p) const { return SignedDistance(p) <= 0; }

}  // namespace tools::mesh
