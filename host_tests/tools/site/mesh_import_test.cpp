// Mesh files of every format the site imports give the same geometry, and
// bad files of each are refused with the file and the place in it.
#include <assimp/Exporter.hpp>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "mesh_files.hpp"
#include "site_test_support.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/mesh_import.hpp"
#include "tools/site/mesh_repair.hpp"

namespace {

using namespace site_test;
using tools::site::LoadMeshFile;
using tools::site::MeshImportOptions;
using tools::site::RepairMesh;

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const tools::ToolError& e) {
    return e.what();
  }
  return "";
}

double ClosedVolume(const tools::site::RepairedMesh& r) {
  double v = 0;
  for (const auto* part : {&r.surface, &r.caps}) {
    for (const auto& t : *part) v += Dot(t.a, Cross(t.b, t.c)) / 6;
  }
  return v;
}

struct Format {
  const char* ext;
  std::function<std::string(const std::vector<Triangle>&)> write;
};

std::vector<Format> Formats() {
  return {{"obj", mesh_files::Obj},
          {"ply", mesh_files::PlyAscii},
          {"ply", mesh_files::PlyBinary},
          {"gltf", mesh_files::Gltf},
          {"glb", mesh_files::Glb},
          {"dxf", mesh_files::Dxf},
          {"stl", [](const std::vector<Triangle>& t) { return tools::mesh::AsciiStl(AsMesh(t)); }}};
}

TEST(MeshImport, EveryFormatGivesTheSameSolid) {
  TempDir dir;
  // A non-convex solid with coordinates float32 holds exactly.
  const std::vector<Triangle> l = LPrism({1, 2, 0.5}, 2, 1.5);
  const double volume = (2 * 2 - 1 * 1) * 1.5;
  int i = 0;
  for (const Format& f : Formats()) {
    SCOPED_TRACE(f.ext);
    std::string name = "l";  // appended: GCC 12's -Wrestrict misreads "l" + std::string at -O2
    name += std::to_string(i++);
    name += ".";
    name += f.ext;
    const std::string path = dir.Write(name, f.write(l));
    const tools::mesh::Mesh m = LoadMeshFile(path, {});
    EXPECT_EQ(m.triangles.size(), l.size());
    const auto b = tools::mesh::Bounds(m);
    EXPECT_NEAR(b.min.x, 1, 1e-6);
    EXPECT_NEAR(b.min.y, 2, 1e-6);
    EXPECT_NEAR(b.min.z, 0.5, 1e-6);  // glTF's y up came back as z up
    EXPECT_NEAR(b.max.z, 2.0, 1e-6);
    const auto r = RepairMesh(m, 1e-5);
    EXPECT_EQ(r.report.holes, 0u) << r.report.Summary();
    EXPECT_EQ(r.report.degenerate, 0u);
    EXPECT_NEAR(ClosedVolume(r), volume, 1e-5);
  }
}

// A one-mesh assimp scene holding the triangles as they are.
std::unique_ptr<aiScene> Scene(const std::vector<Triangle>& tris) {
  auto s = std::make_unique<aiScene>();
  s->mRootNode = new aiNode();
  s->mMaterials = new aiMaterial* [1] { new aiMaterial() };
  s->mNumMaterials = 1;
  s->mMeshes = new aiMesh* [1] { new aiMesh() };
  s->mNumMeshes = 1;
  s->mRootNode->mMeshes = new unsigned[1]{0};
  s->mRootNode->mNumMeshes = 1;
  aiMesh* m = s->mMeshes[0];
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(3 * tris.size());
  m->mVertices = new aiVector3D[m->mNumVertices];
  m->mNumFaces = static_cast<unsigned>(tris.size());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    const Vec3 c[3] = {tris[f].a, tris[f].b, tris[f].c};
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3];
    for (unsigned k = 0; k < 3; ++k) {
      m->mVertices[3 * f + k] =
          aiVector3D(static_cast<float>(c[k].x), static_cast<float>(c[k].y), static_cast<float>(c[k].z));
      m->mFaces[f].mIndices[k] = 3 * f + k;
    }
  }
  return s;
}

// Files assimp writes (z up as written): 3DS, COLLADA declared Z_UP, ASCII
// FBX. The default up axis brings each back z up.
TEST(MeshImport, SceneFormatsComeBackZUp) {
  TempDir dir;
  const std::vector<Triangle> l = LPrism({1, 2, 0.5}, 2, 1.5);
  const auto scene = Scene(l);
  Assimp::Exporter exporter;
  const std::string files[3][2] = {{"3ds", "l.3ds"}, {"collada", "l.dae"}, {"fbxa", "l.fbx"}};
  for (const auto& f : files) {
    SCOPED_TRACE(f[1]);
    const std::string path = dir.dir() + "/" + f[1];
    ASSERT_EQ(exporter.Export(scene.get(), f[0], path), AI_SUCCESS) << exporter.GetErrorString();
    if (f[0] == "collada") {
      std::string text = tools::ReadTextFile(path);
      ASSERT_NE(text.find("Y_UP"), std::string::npos);
      text.replace(text.find("Y_UP"), 4, "Z_UP");
      dir.Write(f[1], text);
    }
    const auto m = LoadMeshFile(path, {});
    EXPECT_EQ(m.triangles.size(), l.size());
    const auto b = tools::mesh::Bounds(m);
    EXPECT_NEAR(b.min.y, 2, 1e-6);
    EXPECT_NEAR(b.min.z, 0.5, 1e-6);
    EXPECT_NEAR(b.max.z, 2.0, 1e-6);
  }
}

TEST(MeshImport, ScaleAndUpAxisAreApplied) {
  TempDir dir;
  const std::string path = dir.Write("mm.obj", mesh_files::Obj(BoxTriangles({0, 0, 0}, {1000, 2000, 3000}, {})));
  MeshImportOptions o;
  o.scale = 0.001;
  o.up = tools::site::UpAxis::kY;  // the file's y is the world's z
  const auto b = tools::mesh::Bounds(LoadMeshFile(path, o));
  EXPECT_NEAR(b.max.z - b.min.z, 2.0, 1e-9);
  EXPECT_NEAR(b.max.y - b.min.y, 3.0, 1e-9);
  EXPECT_NEAR(b.min.y, -3.0, 1e-9);
}

TEST(MeshImport, BadFilesNameTheFileAndThePlace) {
  TempDir dir;
  const auto box = BoxTriangles({0, 0, 0}, {1, 1, 1}, {});
  auto error = [&](const std::string& name, const std::string& bytes) {
    const std::string path = dir.Write(name, bytes);
    const std::string e = ErrorOf([&] { (void)LoadMeshFile(path, {}); });
    EXPECT_HAS(e, path);
    EXPECT_EQ(e.find("internal"), std::string::npos) << e;
    return e;
  };
  EXPECT_HAS(error("empty.obj", ""), "empty.obj");
  EXPECT_HAS(error("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n"), "vertex 2");
  EXPECT_HAS(error("far.obj", "v 0 0 0\nv 1 0 0\nv 0 1e7 0\nf 1 2 3\n"), "out of range");
  EXPECT_HAS(error("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n"), "index.obj");
  EXPECT_HAS(error("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"), "no triangles");
  std::string ply = mesh_files::PlyAscii(box);
  EXPECT_HAS(error("header.ply", "plx" + ply.substr(3)), "header.ply");
  const std::string bin = mesh_files::PlyBinary(box);
  EXPECT_HAS(error("cut.ply", bin.substr(0, bin.size() - 30)), "cut.ply");
  std::string huge = ply;
  huge.replace(huge.find("element face 12"), 15, "element face 4000000000");
  EXPECT_HAS(error("huge.ply", huge), "huge.ply");
  const std::string gltf = mesh_files::Gltf(box);
  EXPECT_HAS(error("cut.gltf", gltf.substr(0, gltf.size() / 2)), "cut.gltf");
  std::string bad_count = gltf;
  bad_count.replace(bad_count.find("\"count\": 36"), 11, "\"count\": 3600000000");
  EXPECT_HAS(error("count.gltf", bad_count), "count.gltf");
  const std::string glb = mesh_files::Glb(box);
  EXPECT_HAS(error("cut.glb", glb.substr(0, glb.size() - 40)), "cut.glb");
  EXPECT_HAS(error("header.glb", "glTX" + glb.substr(4)), "header.glb");
  EXPECT_HAS(error("garbage.dxf", "0\nSECTION\n2\nENTITIES\n0\n3DFACE\n10\nnot-a-number\n"), "garbage.dxf");
  const auto stl = tools::mesh::BinaryStl(AsMesh(box));
  EXPECT_HAS(error("cut.stl", std::string(stl.begin(), stl.end() - 20)), "byte offset");
  EXPECT_HAS(error("nan.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\n"), "line 4");
}

}  // namespace
