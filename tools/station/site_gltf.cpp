#include "tools/station/site_gltf.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "tools/common/tool_error.hpp"

namespace tools::station {
namespace {

constexpr int kFloat = 5126;  // glTF componentType FLOAT
constexpr int kArrayBuffer = 34962;

std::string Base64(const std::vector<std::uint8_t>& bytes) {
  constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i];
    const std::uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const std::uint32_t n = (b0 << 16) | (b1 << 8) | b2;
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[n & 63] : '=';
  }
  return out;
}

void PutFloat(std::vector<std::uint8_t>& buf, double v) {
  const auto f = static_cast<float>(v);
  std::uint8_t b[4];
  std::memcpy(b, &f, 4);  // glTF buffers are little-endian, as the hosts this tool runs on
  buf.insert(buf.end(), b, b + 4);
}

struct Range {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  void Add(const Vec3& p) {
    lo = {std::fmin(lo.x, p.x), std::fmin(lo.y, p.y), std::fmin(lo.z, p.z)};
    hi = {std::fmax(hi.x, p.x), std::fmax(hi.y, p.y), std::fmax(hi.z, p.z)};
  }
};

nlohmann::json Accessor(std::size_t view, std::size_t count, const Range* range) {
  nlohmann::json a = {{"bufferView", view}, {"componentType", kFloat}, {"count", count}, {"type", "VEC3"}};
  if (range != nullptr) {
    a["min"] = {range->lo.x, range->lo.y, range->lo.z};
    a["max"] = {range->hi.x, range->hi.y, range->hi.z};
  }
  return a;
}

// The buffer and the arrays that index it, as the obstacles are added.
struct GltfParts {
  std::vector<std::uint8_t> buffer;
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
  nlohmann::json meshes = nlohmann::json::array(), nodes = nlohmann::json::array();
  std::size_t triangles = 0;
};

// One obstacle's flat-shaded triangles: positions and normals, one mesh, one node.
void AddObstacle(const site::Site& site, const site::Obstacle& obstacle, GltfParts& g) {
  const std::vector<mesh::Triangle> triangles = obstacle.Triangulate();
  g.triangles += triangles.size();
  if (g.triangles > kMaxGltfTriangles) {
    throw ToolError(
        site.path, "obstacles",
        "more than " + std::to_string(kMaxGltfTriangles) + " triangles: too many to draw (simplify the meshes)");
  }
  std::vector<Vec3> positions, normals;
  Range range;
  for (const mesh::Triangle& t : triangles) {
    const Vec3 n = Normalized(Cross(t.b - t.a, t.c - t.a));
    for (const Vec3& p : {t.a, t.b, t.c}) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw ToolError(site.path, obstacle.name(), "a non-finite vertex in the obstacle's surface");
      }
      positions.push_back(p);
      normals.push_back(n);
      range.Add(p);
    }
  }
  if (positions.empty()) return;
  const std::size_t first = g.views.size();
  for (const std::vector<Vec3>* data : {&positions, &normals}) {
    const std::size_t offset = g.buffer.size();
    for (const Vec3& v : *data) {
      PutFloat(g.buffer, v.x);
      PutFloat(g.buffer, v.y);
      PutFloat(g.buffer, v.z);
    }
    g.views.push_back(
        {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", g.buffer.size() - offset}, {"target", kArrayBuffer}});
  }
  g.accessors.push_back(Accessor(first, positions.size(), &range));
  g.accessors.push_back(Accessor(first + 1, normals.size(), nullptr));
  const bool stencil = obstacle.IsStencil();
  g.meshes.push_back(
      {{"name", obstacle.name()},
       {"primitives",
        {{{"attributes", {{"POSITION", first}, {"NORMAL", first + 1}}}, {"material", stencil ? 0 : 1}}}}});
  g.nodes.push_back({{"name", obstacle.name()},
                     {"mesh", g.meshes.size() - 1},
                     {"extras", {{"kind", site::ObstacleKindName(obstacle.Kind())}, {"stencil", stencil}}}});
}

}  // namespace

nlohmann::json SiteGltf(const site::Site& site) {
  GltfParts g;
  for (const site::Obstacle* obstacle : site.AllObstacles()) AddObstacle(site, *obstacle, g);
  nlohmann::json scene_nodes = nlohmann::json::array();
  for (std::size_t i = 0; i < g.nodes.size(); ++i) scene_nodes.push_back(i);
  // The same colours as the SVG pictures: stencils pale blue, other obstacles grey.
  nlohmann::json materials = {
      {{"name", "stencil"},
       {"pbrMetallicRoughness", {{"baseColorFactor", {0.62, 0.73, 0.90, 0.75}}, {"metallicFactor", 0.0}}},
       {"alphaMode", "BLEND"},
       {"doubleSided", true}},
      {{"name", "obstacle"},
       {"pbrMetallicRoughness", {{"baseColorFactor", {0.70, 0.70, 0.70, 1.0}}, {"metallicFactor", 0.0}}},
       {"doubleSided", true}}};
  nlohmann::json gltf = {{"asset", {{"version", "2.0"}, {"generator", "stickslip-station"}}},
                         {"scene", 0},
                         {"scenes", {{{"name", site.name}, {"nodes", scene_nodes}}}},
                         {"nodes", g.nodes},
                         {"meshes", g.meshes},
                         {"materials", materials}};
  if (!g.buffer.empty()) {
    gltf["buffers"] = {
        {{"byteLength", g.buffer.size()}, {"uri", "data:application/octet-stream;base64," + Base64(g.buffer)}}};
    gltf["bufferViews"] = g.views;
    gltf["accessors"] = g.accessors;
  }
  return gltf;
}

}  // namespace tools::station
