// LoadSite: the strict reader of docs/site-format.md.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>

#include "tools/common/atomic_file.hpp"
#include "tools/common/json_reader.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/grid_files.hpp"
#include "tools/site/mesh_import.hpp"
#include "tools/site/mesh_repair.hpp"
#include "tools/site/obstacle_common.hpp"
#include "tools/site/obstacles.hpp"
#include "tools/site/site.hpp"
#include "tools/site/site_inputs.hpp"
#include "tools/tables/image_writer.hpp"

namespace tools::site {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;
constexpr double kMaxCoordM = 2000;  // the core's ±2000 m
constexpr const char* kFormat = "stickslip-site/1";

Vec3 ReadVec(const JsonReader& r, const char* key, double min, double max) {
  double v[3];
  r.NumberArray(key, v, 3, min, max);
  return {v[0], v[1], v[2]};
}

// assimp keeps 32-bit floats: in survey coordinates (northings in the
// millions) they are decimetres apart. Growing the obstacle by that much
// would be conservative but useless, so such a file is refused.
constexpr double kMaxCoordinateErrorM = 0.02;

std::string Millimetres(double m) { return detail::Fmt(std::ceil(m * 1e4) / 10) + " mm"; }

void RequireCoordinatePrecision(const mesh::Mesh& m, const std::string& file) {
  if (m.coordinate_error_m <= kMaxCoordinateErrorM) return;
  throw ToolError(file, "",
                  "its coordinates lose up to " + Millimetres(m.coordinate_error_m) +
                      " in the 32-bit floats the mesh reader keeps (at most " + Millimetres(kMaxCoordinateErrorM) +
                      " allowed): export it in local coordinates (\"frame\": \"local\", placed with "
                      "\"position\"), or as STL, which is read in double precision");
}

std::string CoordinateErrorNote(const mesh::Mesh& m) {
  if (m.coordinate_error_m < 1e-5) return "";
  return "; grown by " + Millimetres(m.coordinate_error_m) + " for the reader's coordinate rounding";
}

Pose ReadPose(const JsonReader& r, bool position_required) {
  const Vec3 position =
      position_required || r.Has("position") ? ReadVec(r, "position", -kMaxCoordM, kMaxCoordM) : Vec3{};
  if (r.Has("rpy_deg") && r.Has("heading_deg")) r.Fail("heading_deg", "give either rpy_deg or heading_deg, not both");
  Vec3 rpy{};
  if (r.Has("rpy_deg")) rpy = ReadVec(r, "rpy_deg", -360, 360) * kDeg;
  if (r.Has("heading_deg")) rpy.z = r.Number("heading_deg", -360, 360) * kDeg;
  return Pose::FromRpy(rpy, position);
}

Grid ReadGrid(const JsonReader& g) {
  g.RequireKeys({"origin", "extent", "voxel", "code_step", "fine_voxel", "fine_code_step", "fine_band"});
  Grid grid;
  grid.origin_m = ReadVec(g, "origin", -kMaxCoordM, kMaxCoordM);
  grid.extent_m = ReadVec(g, "extent", 0.001, 2 * kMaxCoordM);
  grid.voxel_m = g.Number("voxel", 0.001, 10);
  grid.code_step_m = g.NumberOr("code_step", 0.016, 0.0001, 1);
  // Fine bricks: ρ_f divides ρ (2 to 16 per edge); 0 turns them off.
  grid.fine_voxel_m = g.NumberOr("fine_voxel", DefaultFineVoxelM(grid.voxel_m), 0.0, 5.0);
  grid.fine_code_step_m = g.NumberOr("fine_code_step", 0.002, 0.0001, 1);
  grid.fine_band_m = g.NumberOr("fine_band", kDefaultFineBandM, 0.0, 5.0);
  return grid;
}

// Corner and trench stencils take the same fields: a floor at -depth, a wall
// top at height (`wall_tops` names it in the message), slabs `thickness`
// thick.
template <typename SlabParams>
std::pair<Pose, SlabParams> ReadSlabStencil(const JsonReader& r, const char* wall_tops) {
  r.RequireKeys({"type", "name", "fine_band_m", "position", "rpy_deg", "heading_deg", "length", "width", "depth",
                 "height", "thickness"});
  SlabParams p;
  const Pose pose = ReadPose(r, true);
  p.length_m = r.Number("length", 0.01, 1000);
  p.width_m = r.Number("width", 0.01, 1000);
  p.depth_m = r.Number("depth", 0.0, 1000);
  p.height_m = r.NumberOr("height", 0.0, -1000, 1000);
  p.thickness_m = r.NumberOr("thickness", 1.0, 0.01, 100);
  if (p.height_m <= -p.depth_m) r.Fail("height", std::string(wall_tops) + " must be above the floor at -depth");
  return {pose, p};
}

std::unique_ptr<Obstacle> ReadWave(const JsonReader& r) {
  r.RequireKeys({"type", "name", "fine_band_m", "position", "rpy_deg", "heading_deg", "length", "width", "depth",
                 "amplitude", "wavelength", "phase_deg", "thickness"});
  WaveParams p;
  const Pose pose = ReadPose(r, true);
  p.length_m = r.Number("length", 0.01, 1000);
  p.width_m = r.Number("width", 0.01, 1000);
  p.depth_m = r.Number("depth", -1000, 1000);
  p.amplitude_m = r.Number("amplitude", 0.0, 100);
  p.wavelength_m = r.Number("wavelength", 0.01, 1000);
  p.phase_rad = r.NumberOr("phase_deg", 0.0, -360, 360) * kDeg;
  p.thickness_m = r.NumberOr("thickness", 1.0, 0.01, 100);
  return MakeWave(pose, p);
}

struct Loader {
  std::string path;
  std::string base_dir;
  std::string hashed;  // canonical content for the site id
  const Grid* grid = nullptr;
  double budget_bytes = kDefaultMemoryBudgetBytes;
  double data_bytes = 0;
  const SiteFrame* frame = nullptr;
  std::vector<std::string>* notes = nullptr;

  double RemainingBytes() const { return std::max(0.0, budget_bytes - data_bytes); }
  // Survey data readers (site_inputs.hpp): what they load counts against the budget.
  template <typename Read>
  auto ReadInput(Read read) {
    detail::InputContext ctx{*frame, RemainingBytes(), *notes};
    auto out = read(ctx);
    data_bytes += ctx.bytes_used;
    return out;
  }

  std::string ResolveFile(const JsonReader& r, const char* key) {
    const std::string name = r.String(key);
    if (name.empty()) r.Fail(key, "expected a file name, found an empty string");
    std::filesystem::path p(name);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) r.Fail(key, "no such file \"" + p.string() + "\"");
    const std::vector<std::uint8_t> bytes = ReadBinaryFile(p.string());
    hashed += "\n" + name + "\n";
    hashed.append(bytes.begin(), bytes.end());
    return p.string();
  }

  // Flat ground at surface_z, or the surface of an .asc grid.
  Soil ReadSoil(const JsonReader& s) {
    s.RequireKeys({"surface_z", "heightfield", "frame", "nodata", "band"});
    if (s.Has("surface_z") == s.Has("heightfield")) s.Fail("give exactly one of surface_z or heightfield");
    Soil soil;
    if (s.Has("surface_z")) {
      soil.surface_z_m = s.Number("surface_z", -kMaxCoordM, kMaxCoordM);
      return soil;
    }
    const std::string file = ResolveFile(s, "heightfield");
    const HeightGrid hg = ReadInput([&](auto& ctx) { return detail::ReadSurfaceGrid(s, file, ctx); });
    soil.heights_m = hg.heights;
    soil.cols = hg.cols;
    soil.rows = hg.rows;
    soil.x0_m = hg.x0;
    soil.y0_m = hg.y0;
    soil.cell_m = hg.cell;
    soil.surface_z_m = hg.MinHeight();
    return soil;
  }

  std::unique_ptr<Obstacle> ReadObstacle(const JsonReader& r) {
    const std::string type = r.Choice("type", {"box", "cylinder", "mesh", "heightfield", "point_cloud", "corner",
                                               "trench", "wave", "design_surface", "pipe"});
    std::unique_ptr<Obstacle> o;
    if (type == "box") {
      r.RequireKeys({"type", "name", "fine_band_m", "position", "rpy_deg", "heading_deg", "size"});
      o = MakeBox(ReadPose(r, true), ReadVec(r, "size", 0.001, 4000));
    } else if (type == "cylinder") {
      r.RequireKeys({"type", "name", "fine_band_m", "position", "rpy_deg", "heading_deg", "radius", "length"});
      const Pose pose = ReadPose(r, true);
      o = MakeCylinder(pose, r.Number("radius", 0.001, 1000), r.Number("length", 0.001, 4000));
    } else if (type == "mesh") {
      o = ReadMesh(r);
    } else if (type == "heightfield") {
      o = ReadHeightfield(r);
    } else if (type == "point_cloud") {
      o = ReadPointCloud(r);
    } else if (type == "corner") {
      const auto [pose, p] = ReadSlabStencil<CornerParams>(r, "the wall top");
      o = MakeCorner(pose, p);
    } else if (type == "trench") {
      const auto [pose, p] = ReadSlabStencil<TrenchParams>(r, "the wall tops");
      o = MakeTrench(pose, p);
    } else if (type == "design_surface") {
      r.RequireKeys({"type", "name", "fine_band_m", "file", "surface", "thickness", "frame"});
      const std::string file = ResolveFile(r, "file");
      o = ReadInput([&](auto& ctx) { return detail::ReadDesignSurface(r, file, ctx); });
    } else if (type == "pipe") {
      r.RequireKeys({"type", "name", "fine_band_m", "points", "file", "radius", "frame"});
      const std::string file = r.Has("file") ? ResolveFile(r, "file") : std::string();
      o = ReadInput([&](auto& ctx) { return detail::ReadPipe(r, file, ctx); });
    } else {
      o = ReadWave(r);
    }
    o->set_name(r.StringOr("name", ""));
    if (r.Has("fine_band_m")) o->set_fine_band_m(r.Number("fine_band_m", 0.0, 5.0));
    return o;
  }

  // A mesh is in local coordinates unless it says "survey": a CAD model
  // carries its own pose, and is rarely exported in survey coordinates.
  Vec3 MeshSurveyOrigin(const JsonReader& r) const {
    if (r.ChoiceOr("frame", "local", {"survey", "local"}) == "local") return {};
    if (!frame->given) r.Fail("frame", "\"survey\" needs a site_frame at the top level (the survey origin)");
    return frame->origin_m;
  }

  // Any mesh format (mesh_import.hpp), repaired (mesh_repair.hpp), as a
  // solid or a sheet.
  std::unique_ptr<Obstacle> ReadMesh(const JsonReader& r) {
    r.RequireKeys({"type", "name", "fine_band_m", "file", "scale", "up", "weld", "solid", "thickness", "position",
                   "rpy_deg", "heading_deg", "frame"});
    const std::string file = ResolveFile(r, "file");
    MeshImportOptions import;
    import.scale = r.NumberOr("scale", 1.0, 1e-6, 1e6);
    import.survey_origin_m = MeshSurveyOrigin(r);
    const std::string up = r.ChoiceOr("up", "auto", {"auto", "z", "y"});
    import.up = up == "z" ? UpAxis::kZ : up == "y" ? UpAxis::kY : UpAxis::kAuto;
    import.max_file_bytes = RemainingBytes();
    const double weld = r.NumberOr("weld", 1e-5, 0.0, 0.1);
    MeshShape shape;
    shape.solid = r.BoolOr("solid", true);
    if (shape.solid && r.Has("thickness")) r.Fail("thickness", "only a sheet (\"solid\": false) takes a thickness");
    shape.thickness_m = r.NumberOr("thickness", 0.0, 0.0, 10.0);
    const Pose pose = ReadPose(r, false);
    const mesh::Mesh m = LoadMeshFile(file, import);
    const double memory = kStlBytesPerTriangle * static_cast<double>(m.triangles.size());
    if (memory > RemainingBytes()) {
      throw ToolError(file, "",
                      std::to_string(m.triangles.size()) + " triangles need about " + FormatBytes(memory) +
                          " of working memory, over what is left of the memory budget (" +
                          FormatBytes(RemainingBytes()) + "); simplify the mesh or raise --memory-budget");
    }
    data_bytes += memory;
    RequireCoordinatePrecision(m, file);
    RepairedMesh repaired = RepairMesh(m, weld);
    shape.source = file;
    shape.report = repaired.report.Summary() + CoordinateErrorNote(m);
    // Grown by what welding and reading moved, so it still holds the file's
    // surface as written.
    shape.shift_m = repaired.report.weld_shift_m + m.coordinate_error_m;
    for (auto* part : {&repaired.surface, &repaired.caps, &repaired.slivers}) {
      for (auto& t : *part) t = {pose.ToWorld(t.a), pose.ToWorld(t.b), pose.ToWorld(t.c)};
    }
    shape.surface = std::move(repaired.surface);
    shape.caps = std::move(repaired.caps);
    shape.slivers = std::move(repaired.slivers);
    return MakeMeshShape(shape);
  }

  std::unique_ptr<Obstacle> ReadHeightfield(const JsonReader& r) {
    r.RequireKeys({"type", "name", "fine_band_m", "file", "position", "bottom_z", "frame", "nodata", "band"});
    const std::string file = ResolveFile(r, "file");
    const Vec3 shift = r.Has("position") ? ReadVec(r, "position", -kMaxCoordM, kMaxCoordM) : Vec3{};
    HeightGrid g = ReadInput([&](auto& ctx) { return detail::ReadSurfaceGrid(r, file, ctx); });
    g.x0 += shift.x;
    g.y0 += shift.y;
    for (double& h : g.heights) h += shift.z;
    const double lowest = g.MinHeight();
    const double bottom = r.NumberOr("bottom_z", grid->origin_m.z - 5.0, -kMaxCoordM, kMaxCoordM);
    if (!(bottom < lowest)) {
      r.Fail("bottom_z", "must be below the grid's lowest height " + std::to_string(lowest) + " m, found " +
                             std::to_string(bottom));
    }
    return MakeHeightfield(std::move(g), bottom);
  }

  std::unique_ptr<Obstacle> ReadPointCloud(const JsonReader& r) {
    r.RequireKeys(
        {"type", "name", "fine_band_m", "file", "radius", "scale", "position", "rpy_deg", "heading_deg", "frame"});
    const std::string file = ResolveFile(r, "file");
    const double radius = r.NumberOr("radius", 0.0, 0.0, 10.0);
    const double scale = r.NumberOr("scale", 1.0, 1e-6, 1e6);
    const Pose pose = ReadPose(r, false);
    std::vector<Vec3> pts = ReadInput([&](auto& ctx) { return detail::ReadScanPoints(r, file, scale, ctx); });
    for (auto& p : pts) p = pose.ToWorld(p);
    return MakePointCloud(std::move(pts), radius);
  }
};

}  // namespace

Site ParseSite(const std::string& text, const std::string& path, const std::string& base_dir,
               double memory_budget_bytes) {
  const nlohmann::json doc = JsonReader::ParseText(text, path);
  const JsonReader top(doc, path, "");
  top.RequireKeys(
      {"format", "name", "description", "site_frame", "grid", "machine", "suggested_k", "soil", "obstacles"});
  const std::string format = top.String("format");
  if (format != kFormat) {
    top.Fail("format", std::string("expected \"") + kFormat + "\", found \"" + format + "\"");
  }
  Site site;
  site.path = path;
  site.name = top.StringOr("name", std::filesystem::path(path).stem().string());
  if (top.Has("description")) (void)top.String("description");

  site.grid = ReadGrid(top.Object("grid"));
  (void)GridGeometry(site.grid, path);

  const JsonReader m = top.Object("machine");
  m.RequireKeys({"position", "heading_deg"});
  site.machine_position_m = ReadVec(m, "position", -kMaxCoordM, kMaxCoordM);
  site.machine_heading_rad = m.NumberOr("heading_deg", 0.0, -360, 360) * kDeg;

  if (top.Has("suggested_k")) {
    // The controller's boot check takes 0 (none) or 1 mm .. 5 m (core/tables).
    site.suggested_k_m = top.Number("suggested_k", 0.0, 5.0);
    if (site.suggested_k_m > 0 && site.suggested_k_m < 1e-3) {
      top.Fail("suggested_k", "expected 0 (none) or 0.001 m to 5 m, found " + std::to_string(site.suggested_k_m));
    }
    site.has_suggested_k = true;
  }

  if (top.Has("site_frame")) site.frame = detail::ReadSiteFrame(top.Object("site_frame"));
  Loader loader{path, base_dir, "", &site.grid, memory_budget_bytes, 0, &site.frame, &site.data_notes};
  if (top.Has("soil")) site.soil = loader.ReadSoil(top.Object("soil"));

  if (top.Has("obstacles")) {
    const JsonReader list = top.Array("obstacles");
    for (std::size_t i = 0; i < list.Size(); ++i) {
      std::unique_ptr<Obstacle> o = loader.ReadObstacle(list.At(i));
      (o->Kind() == ObstacleKind::kPipe ? site.utilities : site.obstacles).push_back(std::move(o));
    }
  }
  site.site_id = Fnv1a32(doc.dump() + loader.hashed);
  site.data_bytes = loader.data_bytes;
  return site;
}

Site LoadSite(const std::string& path, double memory_budget_bytes) {
  const std::string base = std::filesystem::path(path).parent_path().string();
  return ParseSite(ReadTextFile(path), path, base, memory_budget_bytes);
}

}  // namespace tools::site
