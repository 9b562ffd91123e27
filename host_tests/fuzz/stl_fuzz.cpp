// STL, binary and ASCII (tools::mesh::ParseStl), then what the loaders do
// with a mesh: the closedness check, the volume and the exact queries.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_support.hpp"
#include "tools/common/mesh.hpp"

namespace {

constexpr std::size_t kMaxQueriedTriangles = 256;  // MeshQuery is O(n log n) to build

void UseMesh(const tools::mesh::Mesh& mesh) {
  tools::mesh::Bounds(mesh);
  if (mesh.triangles.size() > kMaxQueriedTriangles) return;
  fuzz::AcceptsOrRefuses([&] {
    tools::mesh::RequireClosed(mesh, "fuzz");
    tools::mesh::SignedVolume(mesh);
    const tools::mesh::MeshQuery query(mesh);
    const tools::mesh::Aabb& box = query.bounds();
    for (const tools::Vec3& p : {box.min, box.max, (box.min + box.max) * 0.5}) {
      query.SignedDistance(p);
      query.SolidDistance(p);
      tools::mesh::WindingNumber(mesh, p);
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  fuzz::AcceptsOrRefuses([&] { UseMesh(tools::mesh::ParseStl(bytes, "fuzz.stl", 0.001)); });
  return 0;
}
