#include "tools/bench/scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "core/kinematics/excavator_kinematics.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/synthetic_excavator.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/tables/compose_image.hpp"
#include "tools/tables/image_writer.hpp"

#if STICKSLIP_BENCH_HAVE_REFERENCE
#include "tools/machine/machine_model.hpp"
#include "tools/site/site.hpp"
#endif

namespace tools::bench {
namespace {

constexpr std::uint32_t kSyntheticMachineId = 0xBE4C0957u;

std::int32_t Um(double m) { return static_cast<std::int32_t>(std::lround(m * 1e6)); }

struct AxisBox {
  const char* name;
  Vec3 min, max;
};

// The synthetic corner: wall face at x = 8 m, floor at z = -1.8 m from x = 4 m,
// soil surface at z = 0 (the machine stands on it; soil is not an obstacle).
const AxisBox kSyntheticBoxes[] = {
    {"stencil-floor", {4.0, -12.0, -7.0}, {8.0, 12.0, -1.8}},
    {"stencil-wall", {8.0, -12.0, -7.0}, {12.0, 12.0, 0.0}},
    {"building", {9.0, -4.0, 0.0}, {12.0, 4.0, 6.0}},
    {"spoil-heap", {-9.0, -5.0, -5.5}, {-6.0, 5.0, 1.0}},
};

double BoxDistance(const AxisBox& b, const Vec3& p) {
  const double dx = std::max({b.min.x - p.x, 0.0, p.x - b.max.x});
  const double dy = std::max({b.min.y - p.y, 0.0, p.y - b.max.y});
  const double dz = std::max({b.min.z - p.z, 0.0, p.z - b.max.z});
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Spheres on an n0 x n1 x n2 lattice filling [lo, hi] (link frame).
void FillBox(std::vector<core::SphereUm>& out, Vec3 lo, Vec3 hi, const int n[3], double r) {
  auto at = [](double a, double b, int i, int count) {
    return count == 1 ? 0.5 * (a + b) : a + (b - a) * i / (count - 1);
  };
  for (int i = 0; i < n[0]; ++i) {
    for (int j = 0; j < n[1]; ++j) {
      for (int k = 0; k < n[2]; ++k) {
        out.push_back({{Um(at(lo.x, hi.x, i, n[0])), Um(at(lo.y, hi.y, j, n[1])), Um(at(lo.z, hi.z, k, n[2]))}, Um(r)});
      }
    }
  }
}

std::vector<ImageLink> SyntheticLinks() {
  ImageLink tracks{"tracks", core::LinkMode::kSticky, {}};
  const int nt[3] = {15, 2, 3};
  FillBox(tracks.spheres, {-2.1, 1.0, 0.3}, {2.1, 1.5, 0.7}, nt, 0.25);
  FillBox(tracks.spheres, {-2.1, -1.5, 0.3}, {2.1, -1.0, 0.7}, nt, 0.25);
  ImageLink house{"house", core::LinkMode::kSticky, {}};
  const int nh[3] = {10, 6, 5};
  FillBox(house.spheres, {-2.0, -1.2, 0.2}, {1.2, 1.2, 1.6}, nh, 0.35);
  ImageLink boom{"boom", core::LinkMode::kSticky, {}};
  const int nb[3] = {30, 2, 2};
  FillBox(boom.spheres, {0.2, -0.25, -0.25}, {5.5, 0.25, 0.25}, nb, 0.22);
  ImageLink stick{"stick", core::LinkMode::kSticky, {}};
  const int ns[3] = {25, 2, 2};
  FillBox(stick.spheres, {0.1, -0.2, -0.2}, {2.8, 0.2, 0.2}, ns, 0.18);
  ImageLink bucket{"bucket", core::LinkMode::kSlippery, {}};
  const int nk[3] = {10, 6, 4};
  FillBox(bucket.spheres, {0.2, -0.55, -0.5}, {1.4, 0.55, 0.0}, nk, 0.15);
  const int nteeth[3] = {1, 17, 1};
  FillBox(bucket.spheres, {1.45, -0.6, 0.0}, {1.45, 0.6, 0.0}, nteeth, 0.06);
  return {tracks, house, boom, stick, bucket};  // 180 + 300 + 120 + 100 + 257 = 957
}

// The 12 triangles of an axis-aligned box, facing outwards.
std::vector<mesh::Triangle> BoxTriangles(const Vec3& lo, const Vec3& hi) {
  auto v = [&](int i) { return Vec3{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z}; };
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<mesh::Triangle> out;
  for (const auto& q : quads) {
    out.push_back({v(q[0]), v(q[1]), v(q[2])});
    out.push_back({v(q[0]), v(q[2]), v(q[3])});
  }
  return out;
}

void ParseInto(Scene& scene, const std::vector<std::uint8_t>& bytes, std::uint32_t machine_id) {
  scene.image_bytes = bytes.size();
  scene.storage.assign((bytes.size() + 3) / 4, 0);
  std::memcpy(scene.storage.data(), bytes.data(), bytes.size());
  core::ImageFault fault{};
  const auto* data = reinterpret_cast<const std::uint8_t*>(scene.storage.data());
  if (core::ParseTablesImage(data, scene.image_bytes, machine_id, scene.tables, fault) != core::Status::kOk) {
    throw ToolError(scene.name, "image",
                    std::string("the benchmark's table image was refused: ") + core::ImageFaultName(fault));
  }
}

}  // namespace

double DegreesOf(core::BinaryAngle a) { return static_cast<double>(a.raw) * (360.0 / 4294967296.0); }

core::BinaryAngle AngleDeg(double degrees) {
  return core::AngleFromMillidegrees(static_cast<std::int32_t>(std::lround(degrees * 1000)));
}

Scene BuildSyntheticScene(double voxel_m) {
  Scene scene;
  scene.name = "synthetic-corner";
  scene.description =
      "synthetic corner stencil (floor, wall), building, spoil heap as boxes; synthetic 957-sphere excavator";
  const auto t0 = std::chrono::steady_clock::now();
  const double origin[3] = {-10.0, -10.0, -5.0};
  const double extent[3] = {20.0, 20.0, 14.0};
  core::VoxelGridGeometry g{};
  const std::int32_t rho = Um(voxel_m);
  g.nx = static_cast<std::uint16_t>(std::ceil(extent[0] / voxel_m));
  g.ny = static_cast<std::uint16_t>(std::ceil(extent[1] / voxel_m));
  g.nz = static_cast<std::uint16_t>(std::ceil(extent[2] / voxel_m));
  g.origin_um = {Um(origin[0]), Um(origin[1]), Um(origin[2])};
  g.voxel_um = rho;
  g.code_step_um = Um(0.016);
  ImageContents c;
  c.machine_id = kSyntheticMachineId;
  c.machine_name = "synthetic-957";
  c.site_id = 0x5C0E;
  c.geometry = g;
  c.codes.resize(std::size_t{g.nx} * g.ny * g.nz);
  const double step_m = g.code_step_um * 1e-6;
  std::size_t idx = 0;
  for (int k = 0; k < g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i, ++idx) {
        // The documented voxel centre, exactly as the core places it.
        const Vec3 p{static_cast<double>(g.origin_um.x + std::int64_t{i} * rho + rho / 2) * 1e-6,
                     static_cast<double>(g.origin_um.y + std::int64_t{j} * rho + rho / 2) * 1e-6,
                     static_cast<double>(g.origin_um.z + std::int64_t{k} * rho + rho / 2) * 1e-6};
        double d = 1e30;
        for (const AxisBox& b : kSyntheticBoxes) d = std::min(d, BoxDistance(b, p));
        // 1 µm below, then floor: the double can never round a code up.
        c.codes[idx] = static_cast<std::uint8_t>(std::clamp(std::floor((d - 1e-6) / step_m), 0.0, 255.0));
      }
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  c.links = SyntheticLinks();
  c.kinematics = tools::SyntheticExcavatorParams();
  c.suggested_k_um = Um(0.1);
  scene.k_m = 0.1;
  ParseInto(scene, BuildTablesImage(c), kSyntheticMachineId);
  scene.map_timing.measured = true;
  scene.map_timing.method = "exact box distances at every voxel centre (no EDT: synthetic scene)";
  scene.map_timing.total_s = std::chrono::duration<double>(t1 - t0).count();
  for (const AxisBox& b : kSyntheticBoxes) {
    PeerSolid s;
    s.name = b.name;
    s.shape = PeerSolid::Shape::kBox;
    s.translation_m = (b.min + b.max) * 0.5;
    s.size_m = b.max - b.min;
    scene.solids.push_back(s);
    s.shape = PeerSolid::Shape::kMesh;
    s.translation_m = {};
    s.triangles = BoxTriangles(b.min, b.max);
    scene.mesh_solids.push_back(std::move(s));
  }
  return scene;
}

Scene LoadImageScene(const std::string& image_path) {
  Scene scene;
  scene.name = image_path;
  scene.description = "table image " + image_path;
  ParseInto(scene, ReadBinaryFile(image_path), core::kAnyMachine);
  scene.name = scene.tables.info.machine_name;
  if (scene.tables.info.suggested_k_um > 0) scene.k_m = scene.tables.info.suggested_k_um * 1e-6;
  return scene;
}

std::vector<std::uint8_t> ImageBytes(const Scene& scene) {
  const auto* data = reinterpret_cast<const std::uint8_t*>(scene.storage.data());
  return {data, data + scene.image_bytes};
}

std::vector<PeerSolid> RefineMeshes(const std::vector<PeerSolid>& meshes, double max_edge_m) {
  std::vector<PeerSolid> out;
  for (const PeerSolid& m : meshes) {
    PeerSolid r = m;
    r.triangles.clear();
    std::vector<mesh::Triangle> todo = m.triangles;
    while (!todo.empty()) {  // each split quarters the area: terminates
      const mesh::Triangle t = todo.back();
      todo.pop_back();
      const double longest = std::max({Norm(t.b - t.a), Norm(t.c - t.b), Norm(t.a - t.c)});
      if (longest <= max_edge_m) {
        r.triangles.push_back(t);
        continue;
      }
      const Vec3 ab = (t.a + t.b) * 0.5, bc = (t.b + t.c) * 0.5, ca = (t.c + t.a) * 0.5;
      todo.push_back({t.a, ab, ca});
      todo.push_back({ab, t.b, bc});
      todo.push_back({ca, bc, t.c});
      todo.push_back({ab, bc, ca});
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<WorldSphere> PlaceSpheres(const core::TablesView& tables, const core::JointAngles& q) {
  const core::ExcavatorPoses poses = core::ForwardKinematics(tables.kinematics, q);
  std::vector<WorldSphere> out;
  out.reserve(tables.model.TotalSpheres());
  for (std::uint32_t l = 0; l < tables.model.link_count && l < core::kExcavatorLinkCount; ++l) {
    const core::LinkModel& link = tables.model.links[l];
    for (std::uint32_t s = 0; s < link.sphere_count; ++s) {
      const core::Vec3Um c = core::Apply(poses.link[l], link.spheres[s].centre_um);
      out.push_back({{c.x * 1e-6, c.y * 1e-6, c.z * 1e-6}, link.spheres[s].radius_um * 1e-6, l});
    }
  }
  return out;
}

#if STICKSLIP_BENCH_HAVE_REFERENCE

bool HaveReferenceTools() { return true; }

namespace {

PeerSolid FromPrimitive(const std::string& name, const site::Primitive& p) {
  PeerSolid s;
  s.name = name;
  s.shape = p.shape == site::Primitive::Shape::kBox ? PeerSolid::Shape::kBox : PeerSolid::Shape::kCylinder;
  std::memcpy(s.rotation, p.pose.rotation.m, sizeof s.rotation);
  s.translation_m = p.pose.translation_m;
  s.size_m = p.size_m;
  return s;
}

}  // namespace

Scene BuildReferenceScene(const std::string& site_path, const std::string& machine_path, double voxel_override_m) {
  Scene scene;
  const site::Site site = site::LoadSite(site_path);
  machine::GeneratedMachine m;
  if (machine_path.empty()) {  // the synthetic excavator (quick smoke runs)
    m.name = "synthetic-957";
    m.machine_id = kSyntheticMachineId;
    m.kinematics = tools::SyntheticExcavatorParams();
    m.links = SyntheticLinks();
    m.suggested_k_m = 0.1;
  } else {
    m = machine::GenerateMachine(machine_path);
  }
  site::MapOptions options;
  options.voxel_override_m = voxel_override_m;
  const site::SiteMap map = site::GenerateSiteMap(site, options);
  scene.name = site.name + " / " + m.name;
  scene.description = "reference site " + site_path + ", " +
                      (machine_path.empty() ? "synthetic 957-sphere excavator" : "machine " + machine_path);
  scene.site_path = site_path;
  scene.machine_path = machine_path;
  scene.voxel_override_m = voxel_override_m;
  scene.map_timing.measured = true;
  scene.map_timing.method = "tools::site::GenerateSiteMap (raster, exact EDT, refinement, quantisation)";
  scene.map_timing.raster_s = map.raster_seconds;
  scene.map_timing.edt_s = map.edt_seconds;
  scene.map_timing.refine_s = map.refine_seconds;
  scene.map_timing.total_s = map.total_seconds;
  scene.map_timing.refined_voxels = map.refined_voxels;
  scene.map_timing.worst_slack_m = map.worst_slack_m;

  const ImageContents c = ComposeImage(site, map, m);
  scene.k_m = c.suggested_k_um * 1e-6;
  ParseInto(scene, BuildTablesImage(c), m.machine_id);

  for (const auto& o : site.obstacles) {
    PeerSolid s;
    s.name = o->name();
    s.shape = PeerSolid::Shape::kMesh;
    s.triangles = o->Triangulate();
    if (s.triangles.empty()) throw ToolError(site_path, o->name(), "obstacle has no triangulation for the FCL peer");
    const std::vector<site::Primitive> prims = o->Primitives();
    for (std::size_t i = 0; i < prims.size(); ++i) {
      scene.solids.push_back(FromPrimitive(o->name() + "[" + std::to_string(i) + "]", prims[i]));
    }
    if (prims.empty()) scene.solids.push_back(s);
    scene.mesh_solids.push_back(std::move(s));
  }
  return scene;
}

bool TimeMapGeneration(const Scene& scene, MapTiming& out) {
  if (scene.site_path.empty()) return false;
  const site::Site site = site::LoadSite(scene.site_path);
  site::MapOptions options;
  options.voxel_override_m = scene.voxel_override_m;
  const site::SiteMap map = site::GenerateSiteMap(site, options);
  out.measured = true;
  out.method = scene.map_timing.method;
  out.raster_s = map.raster_seconds;
  out.edt_s = map.edt_seconds;
  out.refine_s = map.refine_seconds;
  out.total_s = map.total_seconds;
  out.refined_voxels = map.refined_voxels;
  out.worst_slack_m = map.worst_slack_m;
  return true;
}

#else

bool HaveReferenceTools() { return false; }

Scene BuildReferenceScene(const std::string& site_path, const std::string&, double) {
  throw ToolError(site_path, "", "this build has no site/machine libraries (tools/site, tools/machine)");
}

bool TimeMapGeneration(const Scene&, MapTiming&) { return false; }

#endif

}  // namespace tools::bench
