#include "tools/common/mesh_stl_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "tools/common/atomic_file.hpp"
#include "tools/common/mesh_internal.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::mesh {
namespace {

using detail::Fmt;
using detail::FormatPoint;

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

bool InRange(const Vec3& v, double limit_m) {
  return std::fabs(v.x) <= limit_m && std::fabs(v.y) <= limit_m && std::fabs(v.z) <= limit_m;
}

// File units to metres, then into the local frame: both in double, and
// bounded before the subtraction so that it stays exact enough.
class VertexPlacer {
 public:
  VertexPlacer(double scale, const Vec3& origin_m) : scale_(scale), origin_m_(origin_m) {}

  // Puts the vertex, in metres and the local frame, in out; returns why it
  // is out of range, or nothing.
  std::string Place(double x, double y, double z, Vec3& out) {
    const Vec3 file{x * scale_, y * scale_, z * scale_};
    if (!InRange(file, kMaxFileCoordM)) return Reason(x, y, z, kMaxFileCoordM, "");
    max_abs_m_ = std::max({max_abs_m_, std::fabs(file.x), std::fabs(file.y), std::fabs(file.z)});
    out = file - origin_m_;
    if (!InRange(out, kMaxVertexCoordM)) return Reason(x, y, z, kMaxVertexCoordM, " once shifted into the local frame");
    return {};
  }

  // Strtod, the scale and the shift: three double roundings at most.
  double ErrorM() const { return RoundingErrorM(max_abs_m_, 3 * kDoubleRoundoff); }

 private:
  std::string Reason(double x, double y, double z, double limit_m, const char* shifted) const {
    const bool moved = origin_m_.x != 0 || origin_m_.y != 0 || origin_m_.z != 0;
    return "vertex " + FormatPoint(Vec3{x, y, z}) +
           (scale_ == 1.0 ? std::string() : " (times scale " + Fmt(scale_) + ")") +
           " is out of range: expected every coordinate within ±" + Fmt(limit_m) + " m" + (moved ? shifted : "");
  }

  double scale_;
  Vec3 origin_m_;
  double max_abs_m_ = 0;
};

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

Mesh ParseBinary(const std::vector<std::uint8_t>& bytes, const std::string& source, VertexPlacer& placer) {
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
      const std::string wrong = placer.Place(x, y, z, v[k]);
      if (!wrong.empty()) {
        throw ToolError(source, "triangle " + std::to_string(t) + " (byte offset " + std::to_string(off) + ")", wrong);
      }
    }
    m.triangles.push_back({v[0], v[1], v[2]});
  }
  m.coordinate_error_m = placer.ErrorM();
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

Mesh ParseAscii(const std::vector<std::uint8_t>& bytes, const std::string& source, VertexPlacer& placer) {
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
        const std::string wrong = placer.Place(x, y, z, v[k]);
        if (!wrong.empty()) tok.Fail(wrong);
      }
      tok.Expect("endloop");
      tok.Expect("endfacet");
      m.triangles.push_back({v[0], v[1], v[2]});
    }
  }
  if (m.triangles.empty()) throw ToolError(source, "", "ASCII STL contains no triangles");
  m.coordinate_error_m = placer.ErrorM();
  return m;
}

}  // namespace

Mesh ParseStl(const std::vector<std::uint8_t>& bytes, const std::string& source, double scale, const Vec3& origin_m) {
  if (!(scale > 0) || !std::isfinite(scale))
    throw ToolError(source, "", "STL scale must be positive, found " + Fmt(scale));
  VertexPlacer placer(scale, origin_m);
  if (bytes.empty()) throw ToolError(source, "", "empty file: expected a binary or ASCII STL");
  if (bytes.size() >= kBinaryHeaderBytes) {
    const std::uint64_t n = ReadU32Le(bytes.data() + 80);
    if (kBinaryHeaderBytes + n * kBinaryTriangleBytes == bytes.size()) return ParseBinary(bytes, source, placer);
  }
  // Many binary writers start the header with "solid" too: text is ASCII
  // only if it really is text.
  const bool text = LooksLikeText(bytes);
  if (StartsWithSolid(bytes) && text) return ParseAscii(bytes, source, placer);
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
  return ParseBinary(bytes, source, placer);  // reports the size mismatch
}

Mesh LoadStl(const std::string& path, double scale, const Vec3& origin_m) {
  return ParseStl(ReadBinaryFile(path), path, scale, origin_m);
}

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

}  // namespace tools::mesh
