#include "tools/site/mesh_import.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <new>
#include <sstream>
#include <stdexcept>

#include "tools/common/atomic_file.hpp"
#include "tools/common/mesh_stl_io.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::site {
namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

std::string MeshPlace(const aiMesh& m, unsigned index) {
  std::string s = "mesh " + std::to_string(index);
  if (m.mName.length > 0) s += " \"" + std::string(m.mName.C_Str()) + "\"";
  return s;
}

// File coordinates -> metres, z up.
Vec3 ToWorld(const aiVector3D& v, double scale, bool y_up) {
  const Vec3 p{v.x * scale, v.y * scale, v.z * scale};
  return y_up ? Vec3{p.x, -p.z, p.y} : p;  // +90 degrees about x: file +y becomes +z
}

bool IsZero(const Vec3& v) { return v.x == 0 && v.y == 0 && v.z == 0; }

// The world point (x, y, z) is the file's (x, z, -y) when the file is y up.
Vec3 ToFileAxes(const Vec3& world, bool y_up) { return y_up ? Vec3{world.x, world.z, -world.y} : world; }

std::string VertexPlace(const aiMesh& m, unsigned index, unsigned vertex) {
  return MeshPlace(m, index) + ", vertex " + std::to_string(vertex) + " (counting from 0)";
}

std::size_t PlyTypeBytes(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// assimp reserves what a PLY header declares before reading it: a header
// that declares more elements than the rest of the file can hold is refused
// here, at its line, before anything is allocated.
void CheckPlyHeader(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::size_t pos = 0, line_no = 0;
  bool ascii = true;
  double needed = 0, count = 0, element_bytes = 0;
  std::size_t element_line = 0;
  auto close_element = [&] { needed += count * std::max(1.0, element_bytes); };
  while (pos < bytes.size()) {
    const std::size_t end =
        std::min(bytes.size(),
                 static_cast<std::size_t>(
                     std::find(bytes.begin() + static_cast<std::ptrdiff_t>(pos), bytes.end(), '\n') - bytes.begin()));
    std::istringstream line(std::string(bytes.begin() + static_cast<std::ptrdiff_t>(pos),
                                        bytes.begin() + static_cast<std::ptrdiff_t>(end)));
    pos = end + 1;
    ++line_no;
    std::string word;
    line >> word;
    if (word == "format") {
      line >> word;
      ascii = word == "ascii";
    } else if (word == "element") {
      close_element();
      std::string name;
      double n = -1;
      line >> name >> n;
      if (!(n >= 0) || !std::isfinite(n)) {
        throw ToolError(path, "line " + std::to_string(line_no),
                        "malformed PLY header: element \"" + name + "\" needs a count of zero or more");
      }
      count = n;
      element_bytes = 0;
      element_line = line_no;
    } else if (word == "property") {
      std::string type;
      line >> type;
      if (type == "list") line >> type;  // the count's type; a list may be empty
      element_bytes += ascii ? 2.0 : static_cast<double>(std::max<std::size_t>(1, PlyTypeBytes(type)));
    } else if (word == "end_header") {
      close_element();
      const double left = static_cast<double>(bytes.size() - std::min(bytes.size(), pos));
      if (needed > left) {
        throw ToolError(path, "line " + std::to_string(element_line),
                        "the PLY header declares at least " + Num(needed) + " bytes of elements, but only " +
                            Num(left) + " bytes follow it (truncated, or absurd counts)");
      }
      return;
    }
  }
}

const aiScene* Import(Assimp::Importer& importer, const std::string& path) {
  // Node transforms are applied (PreTransformVertices); vertices are not
  // merged here, the repair welds them with its own tolerance and reports
  // it. Points and lines are skipped below: they bound nothing.
  constexpr unsigned kFlags = aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure;
  try {
    const aiScene* scene = importer.ReadFile(path, kFlags);
    if (scene == nullptr) {
      throw ToolError(path, "", std::string("not a readable mesh file: ") + importer.GetErrorString());
    }
    if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
      throw ToolError(path, "", "incomplete mesh file (truncated, or no geometry in it)");
    }
    return scene;
  } catch (const std::bad_alloc&) {
    throw ToolError(path, "", "the file declares more data than can be held in memory (absurd sizes or counts)");
  } catch (const std::length_error&) {
    throw ToolError(path, "", "the file declares more data than can be held in memory (absurd sizes or counts)");
  }
}

void CheckCounts(const aiScene& scene, const std::string& path, double max_triangles) {
  double faces = 0;
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) faces += scene.mMeshes[i]->mNumFaces;
  if (faces > max_triangles) {
    throw ToolError(path, "",
                    Num(faces) + " faces, more than the " + Num(max_triangles) + " a site mesh may have; simplify it");
  }
}

// Returns the largest coordinate magnitude, in metres, before the shift.
double AppendMesh(const aiMesh& m, unsigned index, const std::string& path, const MeshImportOptions& o, bool y_up,
                  mesh::Mesh& out) {
  std::vector<Vec3> v(m.mNumVertices);
  double max_abs_m = 0;
  for (unsigned i = 0; i < m.mNumVertices; ++i) {
    const aiVector3D& a = m.mVertices[i];
    if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(a.z)) {
      throw ToolError(path, MeshPlace(m, index) + ", vertex " + std::to_string(i) + " (counting from 0)",
                      "non-finite vertex coordinate");
    }
    const Vec3 file = ToWorld(a, o.scale, y_up);
    const double file_abs = std::max({std::fabs(file.x), std::fabs(file.y), std::fabs(file.z)});
    if (file_abs > mesh::kMaxFileCoordM) {
      throw ToolError(path, VertexPlace(m, index, i),
                      "vertex (" + Num(a.x) + ", " + Num(a.y) + ", " + Num(a.z) + ")" +
                          (o.scale == 1.0 ? "" : " times scale " + Num(o.scale)) +
                          " is out of range: expected every coordinate within ±" + Num(mesh::kMaxFileCoordM) + " m");
    }
    max_abs_m = std::max(max_abs_m, file_abs);
    v[i] = file - o.survey_origin_m;
    if (std::max({std::fabs(v[i].x), std::fabs(v[i].y), std::fabs(v[i].z)}) > mesh::kMaxVertexCoordM) {
      throw ToolError(path, VertexPlace(m, index, i),
                      "vertex (" + Num(a.x) + ", " + Num(a.y) + ", " + Num(a.z) + ")" +
                          (o.scale == 1.0 ? "" : " times scale " + Num(o.scale)) +
                          " is out of range: expected every coordinate within ±" + Num(mesh::kMaxVertexCoordM) + " m" +
                          (IsZero(o.survey_origin_m) ? "" : " once shifted into the local frame"));
    }
  }
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const aiFace& face = m.mFaces[f];
    if (face.mNumIndices < 3) continue;  // a point or line left in a mixed mesh
    if (face.mNumIndices != 3) {
      throw ToolError(path, MeshPlace(m, index) + ", face " + std::to_string(f) + " (counting from 0)",
                      std::to_string(face.mNumIndices) + " corners after triangulation; expected 3");
    }
    for (unsigned k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= m.mNumVertices) {
        throw ToolError(path, MeshPlace(m, index) + ", face " + std::to_string(f) + " (counting from 0)",
                        "vertex index " + std::to_string(face.mIndices[k]) + " out of range (the mesh has " +
                            std::to_string(m.mNumVertices) + " vertices)");
      }
    }
    out.triangles.push_back({v[face.mIndices[0]], v[face.mIndices[1]], v[face.mIndices[2]]});
  }
  return max_abs_m;
}

}  // namespace

bool ImportsThroughAssimp(const std::string& path) { return Extension(path) != ".stl"; }

mesh::Mesh LoadMeshFile(const std::string& path, const MeshImportOptions& o) {
  if (!(o.scale > 0) || !std::isfinite(o.scale)) {
    throw ToolError(path, "", "mesh scale must be positive, found " + Num(o.scale));
  }
  std::error_code ec;
  const double file_bytes = static_cast<double>(std::filesystem::file_size(path, ec));
  if (ec) throw ToolError(path, "", "cannot read the file's size: " + ec.message());
  if (file_bytes > o.max_file_bytes) {
    throw ToolError(path, "",
                    Num(file_bytes) + " bytes, more than the " + Num(o.max_file_bytes) +
                        " bytes a mesh file may have (the memory budget); simplify it or raise --memory-budget");
  }
  const std::string ext = Extension(path);
  // glTF is y up by its specification; assimp's readers turn the z up of
  // DXF and 3DS, and COLLADA's declared up axis, into its own y up.
  const bool auto_y = ext == ".gltf" || ext == ".glb" || ext == ".dxf" || ext == ".3ds" || ext == ".dae";
  const bool y_up = o.up == UpAxis::kY || (o.up == UpAxis::kAuto && auto_y);
  if (!ImportsThroughAssimp(path)) {
    mesh::Mesh m = mesh::LoadStl(path, o.scale, ToFileAxes(o.survey_origin_m, y_up));
    if (static_cast<double>(m.triangles.size()) > o.max_triangles) {
      throw ToolError(path, "",
                      std::to_string(m.triangles.size()) + " triangles, more than the " + Num(o.max_triangles) +
                          " a site mesh may have; simplify it");
    }
    if (y_up) {
      for (auto& t : m.triangles) {
        for (Vec3* p : {&t.a, &t.b, &t.c}) *p = Vec3{p->x, -p->z, p->y};
      }
    }
    return m;
  }
  if (ext == ".ply") CheckPlyHeader(path, ReadBinaryFile(path));
  Assimp::Importer importer;
  const aiScene* scene = Import(importer, path);
  CheckCounts(*scene, path, o.max_triangles);
  mesh::Mesh out;
  out.source = path;
  double max_abs_m = 0;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    max_abs_m = std::max(max_abs_m, AppendMesh(*scene->mMeshes[i], i, path, o, y_up, out));
  }
  // assimp's own float for each coordinate, then the scale and the shift.
  out.coordinate_error_m = mesh::RoundingErrorM(max_abs_m, mesh::kFloatRoundoff + 2 * mesh::kDoubleRoundoff);
  if (out.triangles.empty()) throw ToolError(path, "", "the file holds no triangles (points and lines bound nothing)");
  return out;
}

}  // namespace tools::site
