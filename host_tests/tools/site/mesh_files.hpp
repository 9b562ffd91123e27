// Writers of small mesh files in the formats the site tools import (OBJ,
// PLY, glTF, GLB, DXF), written here byte by byte so the importer is tested
// against files it did not produce.
#pragma once

#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "tools/common/mesh_types.hpp"

namespace mesh_files {

using tools::Vec3;
using tools::mesh::Triangle;

// Unwelded: three fresh vertices a triangle, as exporters often write.
inline std::string Obj(const std::vector<Triangle>& tris) {
  std::ostringstream s;
  s.precision(17);
  s << "# test mesh\no part\n";
  for (const auto& t : tris) {
    for (const Vec3& v : {t.a, t.b, t.c}) s << "v " << v.x << " " << v.y << " " << v.z << "\n";
  }
  for (std::size_t i = 0; i < tris.size(); ++i) s << "f " << 3 * i + 1 << " " << 3 * i + 2 << " " << 3 * i + 3 << "\n";
  return s.str();
}

inline std::string PlyAscii(const std::vector<Triangle>& tris) {
  std::ostringstream s;
  s.precision(17);
  s << "ply\nformat ascii 1.0\nelement vertex " << 3 * tris.size()
    << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << tris.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& t : tris) {
    for (const Vec3& v : {t.a, t.b, t.c}) s << v.x << " " << v.y << " " << v.z << "\n";
  }
  for (std::size_t i = 0; i < tris.size(); ++i) s << "3 " << 3 * i << " " << 3 * i + 1 << " " << 3 * i + 2 << "\n";
  return s.str();
}

template <typename T>
void Put(std::string& out, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  out.append(b, sizeof v);
}

inline std::string PlyBinary(const std::vector<Triangle>& tris) {
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\nelement vertex " << 3 * tris.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << tris.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string s = h.str();
  for (const auto& t : tris) {
    for (const Vec3& v : {t.a, t.b, t.c}) {
      Put(s, static_cast<float>(v.x));
      Put(s, static_cast<float>(v.y));
      Put(s, static_cast<float>(v.z));
    }
  }
  for (std::size_t i = 0; i < tris.size(); ++i) {
    Put(s, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) Put(s, static_cast<std::int32_t>(3 * i + static_cast<std::size_t>(k)));
  }
  return s;
}

inline std::string Base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t b0 = static_cast<std::uint8_t>(in[i]);
    const std::uint32_t b1 = i + 1 < in.size() ? static_cast<std::uint8_t>(in[i + 1]) : 0;
    const std::uint32_t b2 = i + 2 < in.size() ? static_cast<std::uint8_t>(in[i + 2]) : 0;
    const std::uint32_t n = (b0 << 16) | (b1 << 8) | b2;
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < in.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? k[n & 63] : '=';
  }
  return out;
}

// glTF 2.0 buffers: float32 positions, then uint32 indices. `y_up`: the
// triangles are given z up and written y up, as the specification wants.
struct GltfBuffers {
  std::string bin;
  std::size_t positions_bytes = 0, vertices = 0, indices = 0;
  Vec3 min{1e300, 1e300, 1e300}, max{-1e300, -1e300, -1e300};
};

inline GltfBuffers GltfBin(const std::vector<Triangle>& tris) {
  GltfBuffers b;
  for (const auto& t : tris) {
    for (const Vec3& z_up : {t.a, t.b, t.c}) {
      const Vec3 v{z_up.x, z_up.z, -z_up.y};  // y up
      Put(b.bin, static_cast<float>(v.x));
      Put(b.bin, static_cast<float>(v.y));
      Put(b.bin, static_cast<float>(v.z));
      b.min = {std::min(b.min.x, v.x), std::min(b.min.y, v.y), std::min(b.min.z, v.z)};
      b.max = {std::max(b.max.x, v.x), std::max(b.max.y, v.y), std::max(b.max.z, v.z)};
      ++b.vertices;
    }
  }
  b.positions_bytes = b.bin.size();
  for (std::uint32_t i = 0; i < b.vertices; ++i) Put(b.bin, i);
  b.indices = b.vertices;
  return b;
}

inline std::string GltfJson(const GltfBuffers& b, const std::string& buffer) {
  std::ostringstream s;
  s.precision(9);
  s << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],)"
    << R"( "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],)"
    << R"( "buffers": [{"byteLength": )" << b.bin.size() << buffer << "}],"
    << R"( "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": )" << b.positions_bytes << "},"
    << R"( {"buffer": 0, "byteOffset": )" << b.positions_bytes << R"(, "byteLength": )"
    << b.bin.size() - b.positions_bytes << "}],"
    << R"( "accessors": [{"bufferView": 0, "componentType": 5126, "count": )" << b.vertices
    << R"(, "type": "VEC3", "min": [)" << b.min.x << ", " << b.min.y << ", " << b.min.z << "], \"max\": [" << b.max.x
    << ", " << b.max.y << ", " << b.max.z << "]},"
    << R"( {"bufferView": 1, "componentType": 5125, "count": )" << b.indices << R"(, "type": "SCALAR"}]})";
  return s.str();
}

inline std::string Gltf(const std::vector<Triangle>& tris) {
  const GltfBuffers b = GltfBin(tris);
  return GltfJson(b, R"(, "uri": "data:application/octet-stream;base64,)" + Base64(b.bin) + "\"");
}

inline std::string Glb(const std::vector<Triangle>& tris) {
  const GltfBuffers b = GltfBin(tris);
  std::string json = GltfJson(b, "");
  while (json.size() % 4 != 0) json += ' ';
  std::string bin = b.bin;
  while (bin.size() % 4 != 0) bin += '\0';
  std::string s = "glTF";
  Put(s, std::uint32_t{2});
  Put(s, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  Put(s, static_cast<std::uint32_t>(json.size()));
  s += "JSON" + json;
  Put(s, static_cast<std::uint32_t>(bin.size()));
  s += std::string("BIN\0", 4) + bin;
  return s;
}

// AutoCAD DXF, one 3DFACE per triangle (the fourth corner repeats the third).
inline std::string Dxf(const std::vector<Triangle>& tris) {
  std::ostringstream s;
  s.precision(17);
  s << "0\nSECTION\n2\nENTITIES\n";
  for (const auto& t : tris) {
    s << "0\n3DFACE\n8\n0\n";
    const Vec3 c[4] = {t.a, t.b, t.c, t.c};
    for (int k = 0; k < 4; ++k) {
      s << 10 + k << "\n" << c[k].x << "\n" << 20 + k << "\n" << c[k].y << "\n" << 30 + k << "\n" << c[k].z << "\n";
    }
  }
  s << "0\nENDSEC\n0\nEOF\n";
  return s.str();
}

}  // namespace mesh_files
