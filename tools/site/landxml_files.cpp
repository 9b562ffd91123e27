#include "tools/site/landxml_files.hpp"

#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <unordered_map>

#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/site_frame.hpp"

namespace tools::site {
namespace {

std::string Num(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.10g", v);
  return s;
}

// "line N" of a byte offset into the text.
struct Lines {
  const std::string& text;
  std::string At(std::ptrdiff_t offset) const {
    const auto end = text.begin() + std::clamp<std::ptrdiff_t>(offset, 0, static_cast<std::ptrdiff_t>(text.size()));
    return "line " + std::to_string(1 + std::count(text.begin(), end, '\n'));
  }
  std::string At(const pugi::xml_node& n) const { return At(n.offset_debug()); }
};

// Whitespace-separated numbers of an element's text.
bool Numbers(const char* s, double* out, std::size_t n) {
  const char* end = s + std::strlen(s);
  for (std::size_t i = 0; i < n; ++i) {
    while (s < end && (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r' || *s == ',')) ++s;
    if (s < end && *s == '+') ++s;
    const auto [ptr, ec] = std::from_chars(s, end, out[i]);
    if (ec != std::errc() || !std::isfinite(out[i])) return false;
    s = ptr;
  }
  while (s < end && (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r')) ++s;
  return s == end;
}

// Metres per file unit, from <Units><Metric|Imperial linearUnit=".."/>.
double LinearUnit(const pugi::xml_node& root, const Lines& lines, const std::string& path) {
  const pugi::xml_node units = root.child("Units");
  for (const pugi::xml_node& u : units.children()) {
    const std::string unit = u.attribute("linearUnit").as_string();
    if (unit.empty()) continue;
    if (unit == "meter" || unit == "metre") return 1.0;
    if (unit == "millimeter") return 1e-3;
    if (unit == "centimeter") return 1e-2;
    if (unit == "kilometer") return 1e3;
    if (unit == "foot" || unit == "internationalFoot") return 0.3048;
    if (unit == "USSurveyFoot") return 1200.0 / 3937.0;
    throw ToolError(path, lines.At(u),
                    "linearUnit \"" + unit + "\"; expected meter, millimeter, centimeter, foot or USSurveyFoot");
  }
  return 1.0;
}

std::string Crs(const pugi::xml_node& root) {
  const pugi::xml_node cs = root.child("CoordinateSystem");
  if (!cs) return "";
  if (const char* wkt = cs.attribute("ogcWktCode").as_string(); *wkt) return wkt;
  if (const char* epsg = cs.attribute("epsgCode").as_string(); *epsg) return std::string("EPSG:") + epsg;
  return "";
}

pugi::xml_node PickSurface(const pugi::xml_node& root, const std::string& wanted, const std::string& path) {
  std::vector<pugi::xml_node> all;
  std::string names;
  for (const pugi::xml_node& s : root.child("Surfaces").children("Surface")) {
    all.push_back(s);
    names += std::string(names.empty() ? "" : ", ") + "\"" + s.attribute("name").as_string() + "\"";
  }
  if (all.empty()) throw ToolError(path, "", "no <Surfaces><Surface> in the file: expected a LandXML TIN surface");
  if (wanted.empty()) {
    if (all.size() == 1) return all[0];
    throw ToolError(path, "",
                    "it holds " + std::to_string(all.size()) + " surfaces (" + names + "); say which with \"surface\"");
  }
  for (const auto& s : all) {
    if (wanted == s.attribute("name").as_string()) return s;
  }
  throw ToolError(path, "", "no surface named \"" + wanted + "\"; it holds " + names);
}

// The points, by id, in metres in the local frame.
std::unordered_map<std::string, std::uint32_t> ReadPoints(const pugi::xml_node& pnts, double unit, const Vec3& origin,
                                                          const Lines& lines, const std::string& path, double max_bytes,
                                                          LandXmlSurface& out) {
  std::unordered_map<std::string, std::uint32_t> ids;
  for (const pugi::xml_node& p : pnts.children("P")) {
    const std::string id = p.attribute("id").as_string();
    if (id.empty()) throw ToolError(path, lines.At(p), "a <P> without an id");
    double ne[3];
    if (!Numbers(p.child_value(), ne, 3)) {
      throw ToolError(path, lines.At(p),
                      "point \"" + id +
                          "\": expected three finite numbers \"northing easting "
                          "elevation\", found \"" +
                          std::string(p.child_value()).substr(0, 60) + "\"");
    }
    // LandXML order is northing, easting, elevation: x is the easting.
    const Vec3 local{ne[1] * unit - origin.x, ne[0] * unit - origin.y, ne[2] * unit - origin.z};
    if (!(std::fabs(local.x) <= kMaxDataCoordM && std::fabs(local.y) <= kMaxDataCoordM &&
          std::fabs(local.z) <= kMaxDataCoordM)) {
      throw ToolError(path, lines.At(p),
                      "point \"" + id + "\" lies at (" + Num(local.x) + ", " + Num(local.y) + ", " + Num(local.z) +
                          ") m in the local frame; expected within ±" + Num(kMaxDataCoordM) +
                          " m (is the site frame's origin right?)");
    }
    if (kTinBytesPerFace / 2 * static_cast<double>(out.tin.vertices.size() + 1) > max_bytes) {
      throw ToolError(path, lines.At(p),
                      "too many points for what is left of the memory budget (" + FormatBytes(max_bytes) +
                          "); thin the surface or raise --memory-budget");
    }
    if (!ids.emplace(id, static_cast<std::uint32_t>(out.tin.vertices.size())).second) {
      throw ToolError(path, lines.At(p), "point id \"" + id + "\" is used twice");
    }
    out.tin.vertices.push_back(local);
  }
  return ids;
}

void ReadFaces(const pugi::xml_node& faces, const std::unordered_map<std::string, std::uint32_t>& ids,
               const Lines& lines, const std::string& path, double max_bytes, LandXmlSurface& out) {
  for (const pugi::xml_node& f : faces.children("F")) {
    if (f.attribute("i").as_int() == 1) {  // invisible: a hole in the surface
      ++out.hidden_faces;
      continue;
    }
    char a[3][64];
    int used = 0;
    if (std::sscanf(f.child_value(), " %63s %63s %63s %n", a[0], a[1], a[2], &used) != 3 ||
        f.child_value()[used] != '\0') {
      throw ToolError(
          path, lines.At(f),
          "expected three point ids \"a b c\", found \"" + std::string(f.child_value()).substr(0, 60) + "\"");
    }
    std::array<std::uint32_t, 3> face{};
    for (int k = 0; k < 3; ++k) {
      const auto it = ids.find(a[k]);
      if (it == ids.end()) throw ToolError(path, lines.At(f), std::string("no point with id \"") + a[k] + "\"");
      face[static_cast<std::size_t>(k)] = it->second;
    }
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2]) {
      throw ToolError(path, lines.At(f), "the face repeats a point");
    }
    if (kTinBytesPerFace * static_cast<double>(out.tin.faces.size() + 1) > max_bytes) {
      throw ToolError(path, lines.At(f),
                      "too many faces for what is left of the memory budget (" + FormatBytes(max_bytes) +
                          "); thin the surface or raise --memory-budget");
    }
    out.tin.faces.push_back(face);
  }
}

// The document's <LandXML> root, or a ToolError at the line where it is not.
pugi::xml_node LandXmlRoot(pugi::xml_document& doc, const std::string& text, const std::string& path,
                           const Lines& lines) {
  const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
  if (!parsed) {
    throw ToolError(path, lines.At(parsed.offset), std::string("not well-formed XML: ") + parsed.description());
  }
  const pugi::xml_node root = doc.child("LandXML");
  if (!root) throw ToolError(path, lines.At(doc.first_child()), "expected a <LandXML> root element");
  return root;
}

}  // namespace

LandXmlSurface ParseLandXmlSurface(const std::string& text, const std::string& path, const std::string& surface,
                                   const Vec3& origin, double max_bytes) {
  const Lines lines{text};
  pugi::xml_document doc;
  const pugi::xml_node root = LandXmlRoot(doc, text, path, lines);
  LandXmlSurface out;
  out.crs = Crs(root);
  const double unit = LinearUnit(root, lines, path);
  const pugi::xml_node s = PickSurface(root, surface, path);
  out.name = s.attribute("name").as_string();
  const pugi::xml_node def = s.child("Definition");
  if (!def) throw ToolError(path, lines.At(s), "the surface has no <Definition>");
  const std::string type = def.attribute("surfType").as_string();
  if (type != "TIN") throw ToolError(path, lines.At(def), "surfType \"" + type + "\"; expected \"TIN\"");
  const auto ids = ReadPoints(def.child("Pnts"), unit, origin, lines, path, max_bytes, out);
  ReadFaces(def.child("Faces"), ids, lines, path, max_bytes, out);
  if (out.tin.faces.empty()) throw ToolError(path, lines.At(def), "the surface has no (visible) faces");
  return out;
}

namespace {

struct Structure {
  double e = 0, n = 0;
  double sump = NAN;
  std::unordered_map<std::string, double> inverts;  // by pipe name
};

std::unordered_map<std::string, Structure> ReadStructures(const pugi::xml_node& network, double unit,
                                                          const Lines& lines, const std::string& path) {
  std::unordered_map<std::string, Structure> out;
  for (const pugi::xml_node& s : network.child("Structs").children("Struct")) {
    const std::string name = s.attribute("name").as_string();
    double ne[2];
    if (name.empty() || !Numbers(s.child_value("Center"), ne, 2)) {
      throw ToolError(path, lines.At(s), "a <Struct> needs a name and a <Center> of two numbers \"northing easting\"");
    }
    Structure st{ne[1] * unit, ne[0] * unit, NAN, {}};
    if (s.attribute("elevSump")) st.sump = s.attribute("elevSump").as_double(NAN) * unit;
    for (const pugi::xml_node& inv : s.children("Invert")) {
      const double elev = inv.attribute("elev").as_double(NAN);
      if (!std::isfinite(elev)) throw ToolError(path, lines.At(inv), "an <Invert> without a finite elev");
      st.inverts[inv.attribute("refPipe").as_string()] = elev * unit;
    }
    if (!out.emplace(name, st).second)
      throw ToolError(path, lines.At(s), "structure \"" + name + "\" is defined twice");
  }
  return out;
}

// The centreline end at a structure: its centre, a radius above the invert.
Vec3 PipeEnd(const Structure& s, const std::string& pipe, double radius, const Vec3& origin, const pugi::xml_node& at,
             const Lines& lines, const std::string& path) {
  const auto inv = s.inverts.find(pipe);
  const double invert = inv != s.inverts.end() ? inv->second : s.sump;
  if (!std::isfinite(invert)) {
    throw ToolError(path, lines.At(at),
                    "pipe \"" + pipe + "\": its structure gives no <Invert> for it and no elevSump");
  }
  const Vec3 v = Vec3{s.e, s.n, invert + radius} - origin;
  if (!(std::fabs(v.x) <= kMaxDataCoordM && std::fabs(v.y) <= kMaxDataCoordM && std::fabs(v.z) <= kMaxDataCoordM)) {
    throw ToolError(path, lines.At(at),
                    "pipe \"" + pipe + "\" ends at (" + Num(v.x) + ", " + Num(v.y) + ", " + Num(v.z) +
                        ") m in the local frame; expected within ±" + Num(kMaxDataCoordM) + " m");
  }
  return v;
}

}  // namespace

std::vector<PipeRun> ParseLandXmlPipes(const std::string& text, const std::string& path, const Vec3& origin,
                                       double max_bytes, std::string* crs_found) {
  const Lines lines{text};
  pugi::xml_document doc;
  const pugi::xml_node root = LandXmlRoot(doc, text, path, lines);
  const double unit = LinearUnit(root, lines, path);
  if (crs_found) *crs_found = Crs(root);
  std::vector<PipeRun> runs;
  for (const pugi::xml_node& net : root.child("PipeNetworks").children("PipeNetwork")) {
    const auto structs = ReadStructures(net, unit, lines, path);
    for (const pugi::xml_node& p : net.child("Pipes").children("Pipe")) {
      const std::string name = p.attribute("name").as_string();
      auto find = [&](const char* key) {
        const auto it = structs.find(p.attribute(key).as_string());
        if (it == structs.end()) {
          throw ToolError(path, lines.At(p), "pipe \"" + name + "\": " + key + " names no structure of its network");
        }
        return it->second;
      };
      pugi::xml_node shape = p.child("CircPipe");
      const double diameter = shape.attribute("diameter").as_double(NAN) * unit;
      if (!(diameter / 2 >= 0.005 && diameter / 2 <= 5)) {
        throw ToolError(
            path, lines.At(p),
            "pipe \"" + name + "\": expected <CircPipe diameter> of 0.01 to 10 m, found " + Num(diameter) + " m");
      }
      if (100.0 * static_cast<double>(runs.size() + 1) > max_bytes) {
        throw ToolError(path, lines.At(p), "too many pipes for what is left of the memory budget");
      }
      const double r = diameter / 2;
      runs.push_back({{PipeEnd(find("refStart"), name, r, origin, p, lines, path),
                       PipeEnd(find("refEnd"), name, r, origin, p, lines, path)},
                      r});
    }
  }
  if (runs.empty()) throw ToolError(path, "", "no <PipeNetworks><PipeNetwork><Pipes><Pipe> in the file");
  return runs;
}

std::vector<PipeRun> LoadLandXmlPipes(const std::string& path, const Vec3& origin, double max_bytes,
                                      std::string* crs_found) {
  return ParseLandXmlPipes(ReadTextFile(path), path, origin, max_bytes, crs_found);
}

LandXmlSurface LoadLandXmlSurface(const std::string& path, const std::string& surface, const Vec3& origin,
                                  double max_bytes) {
  return ParseLandXmlSurface(ReadTextFile(path), path, surface, origin, max_bytes);
}

}  // namespace tools::site
