#include "tools/machine/machine_model.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "core/tables/image_format.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/json_reader.hpp"
#include "tools/common/mesh.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/machine/sphere_cover.hpp"

namespace tools::machine {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMaxCoordM = 50.0;  // any part of an excavator link is within 50 m of its frame
constexpr double kMaxSizeM = 50.0;
constexpr double kMaxRadiusM = 5.0;

std::int32_t Um(double m) { return static_cast<std::int32_t>(std::llround(m * 1e6)); }

Vec3 ReadVec(const JsonReader& r, const char* key, double min, double max) {
  double v[3];
  r.NumberArray(key, v, 3, min, max);
  return {v[0], v[1], v[2]};
}

Vec3 ReadVecOr(const JsonReader& r, const char* key, Vec3 fallback, double min, double max) {
  return r.Has(key) ? ReadVec(r, key, min, max) : fallback;
}

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

Part ReadPart(const JsonReader& item, const std::string& base_dir) {
  const std::string type = item.Choice("type", {"box", "cylinder", "capsule", "sphere", "mesh"});
  Part part;
  if (type == "box") {
    item.RequireKeys({"type", "centre_m", "size_m", "rpy_deg"});
    const Vec3 rpy = ReadVecOr(item, "rpy_deg", {}, -360, 360) * kDeg;
    part = Part::Box(ReadVec(item, "centre_m", -kMaxCoordM, kMaxCoordM), ReadVec(item, "size_m", 1e-3, kMaxSizeM), rpy);
  } else if (type == "cylinder" || type == "capsule") {
    item.RequireKeys({"type", "from_m", "to_m", "radius_m"});
    const Vec3 from = ReadVec(item, "from_m", -kMaxCoordM, kMaxCoordM);
    const Vec3 to = ReadVec(item, "to_m", -kMaxCoordM, kMaxCoordM);
    const double radius = item.Number("radius_m", 1e-3, kMaxRadiusM);
    if (Norm(to - from) < 1e-3) {
      item.Fail("to_m", "must be at least 1 mm from from_m (the " + type + "'s axis); found " + Fmt(Norm(to - from)) +
                            " m" + (type == "capsule" ? "; use a sphere" : ""));
    }
    part = type == "cylinder" ? Part::Cylinder(from, to, radius) : Part::Capsule(from, to, radius);
  } else if (type == "sphere") {
    item.RequireKeys({"type", "centre_m", "radius_m"});
    part = Part::Sphere(ReadVec(item, "centre_m", -kMaxCoordM, kMaxCoordM), item.Number("radius_m", 1e-3, kMaxRadiusM));
  } else {
    item.RequireKeys({"type", "file", "scale", "position_m", "rpy_deg"});
    const std::string file = item.String("file");
    const double scale = item.NumberOr("scale", 1.0, 1e-6, 1e3);
    const Vec3 pos = ReadVecOr(item, "position_m", {}, -kMaxCoordM, kMaxCoordM);
    const Vec3 rpy = ReadVecOr(item, "rpy_deg", {}, -360, 360) * kDeg;
    if (file.empty()) item.Fail("file", "expected the path of an STL file, found an empty string");
    const std::filesystem::path resolved = std::filesystem::path(file).is_absolute()
                                               ? std::filesystem::path(file)
                                               : std::filesystem::path(base_dir) / file;
    mesh::Mesh m;
    try {
      m = mesh::LoadStl(resolved.string(), scale);
      mesh::RequireClosed(m, "");
    } catch (const ToolError& e) {
      item.Fail("file", "mesh \"" + file + "\" is unusable: " + e.what());
    }
    m = mesh::Transformed(m, rpy, pos);
    const double volume = mesh::SignedVolume(m);
    if (!(volume > 0)) {
      item.Fail("file", "mesh \"" + file + "\" encloses a volume of " + Fmt(volume) +
                            " m^3; expected a positive volume (triangles facing outwards)");
    }
    for (const mesh::Triangle& t : m.triangles) {
      for (const Vec3& v : {t.a, t.b, t.c}) {
        if (std::fabs(v.x) > kMaxCoordM || std::fabs(v.y) > kMaxCoordM || std::fabs(v.z) > kMaxCoordM) {
          item.Fail("file", "mesh \"" + file + "\" reaches beyond " + Fmt(kMaxCoordM) +
                                " m of the link frame; check \"scale\" (file units to metres)");
        }
      }
    }
    part = Part::Mesh(m);
  }
  part.what = item.path();
  return part;
}

void ReadJointLimits(const JsonReader& k, core::ExcavatorParams& p) {
  const JsonReader limits = k.Object("joint_limits_deg");
  limits.RequireKeys({"swing", "boom", "stick", "bucket"});
  const char* joints[core::kJointCount] = {"swing", "boom", "stick", "bucket"};
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
    double v[2];
    limits.NumberArray(joints[j], v, 2, -180, 180);
    if (!(v[0] < v[1])) {
      limits.Fail(joints[j],
                  "out of range: the minimum (" + Fmt(v[0]) + ") must be below the maximum (" + Fmt(v[1]) + ")");
    }
    p.joint_min[j] = AngleFromDegrees(v[0]);
    p.joint_max[j] = AngleFromDegrees(v[1]);
  }
  const JsonReader rates = k.Object("joint_rate_max_deg_per_s");
  rates.RequireKeys({"swing", "boom", "stick", "bucket"});
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
    p.joint_rate_max_per_s[j] = AngleFromDegrees(rates.Number(joints[j], 0.01, 179));
  }
}

// A link's accuracy regions (docs/machine-format.md): boxes in the link
// frame whose spheres reach at most their own target β beyond the solid.
std::vector<AccuracyRegion> ReadRegions(const JsonReader& link) {
  std::vector<AccuracyRegion> out;
  if (!link.Has("accuracy_regions")) return out;
  const JsonReader list = link.Array("accuracy_regions");
  if (list.Size() > kMaxAccuracyRegions) {
    list.Fail("has " + std::to_string(list.Size()) + " regions; expected at most " +
              std::to_string(kMaxAccuracyRegions));
  }
  for (std::size_t i = 0; i < list.Size(); ++i) {
    const JsonReader item = list.At(i);
    item.RequireKeys({"name", "centre_m", "size_m", "rpy_deg", "target_accuracy_m"});
    AccuracyRegion r;
    r.name = item.String("name");
    if (r.name.empty() || r.name.size() > 24) {
      item.Fail("name", "expected 1 to 24 bytes, found \"" + r.name + "\"");
    }
    for (const AccuracyRegion& other : out) {
      if (other.name == r.name) item.Fail("name", "\"" + r.name + "\" names two regions of this link");
    }
    const Vec3 rpy = ReadVecOr(item, "rpy_deg", {}, -360, 360) * kDeg;
    r.box =
        Part::Box(ReadVec(item, "centre_m", -kMaxCoordM, kMaxCoordM), ReadVec(item, "size_m", 1e-3, kMaxSizeM), rpy);
    r.accuracy_m = item.Number("target_accuracy_m", kMinRegionAccuracyM, kMaxAccuracyM);
    out.push_back(r);
  }
  return out;
}

core::ExcavatorParams ReadKinematics(const JsonReader& k) {
  k.RequireKeys({"swing_height_m", "boom_foot_x_m", "boom_foot_z_m", "boom_length_m", "stick_length_m",
                 "bucket_length_m", "joint_limits_deg", "joint_rate_max_deg_per_s"});
  core::ExcavatorParams p{};
  p.base_position_um = {0, 0, 0};
  p.base_heading = {0};
  p.swing_height_um = Um(k.Number("swing_height_m", 0, 10));
  p.boom_foot_x_um = Um(k.Number("boom_foot_x_m", -5, 5));
  p.boom_foot_z_um = Um(k.Number("boom_foot_z_m", -5, 5));
  p.boom_length_um = Um(k.Number("boom_length_m", 0.5, 30));
  p.stick_length_um = Um(k.Number("stick_length_m", 0.3, 30));
  p.bucket_length_um = Um(k.Number("bucket_length_m", 0.1, 10));
  ReadJointLimits(k, p);
  return p;
}

}  // namespace

core::BinaryAngle AngleFromDegrees(double degrees) {
  if (degrees >= 180.0) return {std::numeric_limits<std::int32_t>::max()};
  if (degrees <= -180.0) return {std::numeric_limits<std::int32_t>::min()};
  return core::AngleFromMillidegrees(static_cast<std::int32_t>(std::llround(degrees * 1000.0)));
}

std::size_t GeneratedMachine::TotalSpheres() const {
  std::size_t n = 0;
  for (const ImageLink& l : links) n += l.spheres.size();
  return n;
}

MachineDescription ParseMachineDescription(const std::string& text, const std::string& path) {
  const nlohmann::json json = JsonReader::ParseText(text, path);
  const JsonReader root(json, path, "");
  root.RequireKeys(
      {"format_version", "name", "description", "target_accuracy_m", "suggested_k_m", "kinematics", "links"});
  (void)root.IntegerOr("format_version", 1, 1, 1);
  (void)root.StringOr("description", "");
  MachineDescription d;
  d.path = path;
  d.machine_id = Fnv1a32(json.dump());
  d.name = root.String("name");
  if (d.name.empty() || d.name.size() > core::image::kMachineNameBytes) {
    root.Fail("name", "expected 1 to " + std::to_string(core::image::kMachineNameBytes) + " bytes, found \"" + d.name +
                          "\" (" + std::to_string(d.name.size()) + " bytes)");
  }
  d.target_accuracy_m = root.NumberOr("target_accuracy_m", 0.10, kMinAccuracyM, kMaxAccuracyM);
  d.suggested_k_m = root.NumberOr("suggested_k_m", 0.10, 0.0, 5.0);
  // The controller's boot check takes 0 (none) or 1 mm .. 5 m (core/tables).
  if (d.suggested_k_m > 0 && d.suggested_k_m < 1e-3) {
    root.Fail("suggested_k_m", "expected 0 (none) or 0.001 m to 5 m, found " + std::to_string(d.suggested_k_m));
  }
  d.kinematics = ReadKinematics(root.Object("kinematics"));

  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  const JsonReader links = root.Object("links");
  links.RequireKeys({kLinkNames[0], kLinkNames[1], kLinkNames[2], kLinkNames[3], kLinkNames[4]});
  for (std::uint32_t l = 0; l < core::kExcavatorLinkCount; ++l) {
    const JsonReader link = links.Object(kLinkNames[l]);
    link.RequireKeys({"mode", "geometry", "accuracy_regions"});
    LinkDescription ld;
    ld.name = kLinkNames[l];
    // Method §4: only the bucket moves earth, so only it slides by default.
    const std::string mode =
        link.ChoiceOr("mode", l == core::kLinkBucket ? "slippery" : "sticky", {"sticky", "slippery"});
    ld.mode = mode == "slippery" ? core::LinkMode::kSlippery : core::LinkMode::kSticky;
    const JsonReader geometry = link.Array("geometry");
    // The controller checks every link; one without parts would have no
    // spheres, and nothing would keep it off the obstacles.
    if (geometry.Size() == 0) {
      geometry.Fail(
          "is empty; every link is checked for collisions and needs at least one part (docs/machine-format.md)");
    }
    for (std::size_t i = 0; i < geometry.Size(); ++i) ld.geometry.Add(ReadPart(geometry.At(i), base_dir));
    ld.regions = ReadRegions(link);
    d.links.push_back(std::move(ld));
  }
  return d;
}

MachineDescription LoadMachineDescription(const std::string& path) {
  return ParseMachineDescription(ReadTextFile(path), path);
}

GeneratedMachine GenerateMachine(const std::string& path, double accuracy_m, bool progress) {
  return GenerateMachine(LoadMachineDescription(path), accuracy_m, progress);
}

GeneratedMachine GenerateMachine(const MachineDescription& d, double accuracy_m, bool progress) {
  const std::string& path = d.path;
  GeneratedMachine g;
  g.name = d.name;
  g.machine_id = d.machine_id;
  g.kinematics = d.kinematics;
  g.suggested_k_m = d.suggested_k_m;
  g.target_accuracy_m = d.target_accuracy_m;
  if (accuracy_m > 0) {
    if (accuracy_m < kMinAccuracyM || accuracy_m > kMaxAccuracyM) {
      throw ToolError(path, "accuracy",
                      "out of range: expected a sphere accuracy in [" + Fmt(kMinAccuracyM) + ", " + Fmt(kMaxAccuracyM) +
                          "] m, found " + Fmt(accuracy_m));
    }
    g.target_accuracy_m = accuracy_m;
  }
  if (progress) {
    std::fprintf(stderr, "machine %s (%s): spheres at %.3f m accuracy\n", d.name.c_str(), path.c_str(),
                 g.target_accuracy_m);
  }
  for (const LinkDescription& link : d.links) {
    CoverOptions o;
    o.accuracy_m = g.target_accuracy_m;
    o.progress = progress;
    o.label = "links." + link.name;
    o.file = path;
    o.regions = link.regions;
    const CoverResult c = CoverLink(link.geometry, o);
    if (c.spheres.empty()) {
      throw ToolError(path, "links." + link.name + ".geometry",
                      "yields no spheres; every link is checked for collisions and needs a solid with a volume; "
                      "no image written");
    }
    if (c.uncovered_cells != 0) {
      throw ToolError(path, "links." + link.name,
                      "the sphere model leaves " + std::to_string(c.uncovered_cells) +
                          " cells of the link's coverage certificate uncovered, so it cannot be proven to "
                          "contain the link; no image written. This is a defect of the sphere cover, not of "
                          "the file: please report it with this machine file; a different "
                          "target_accuracy_m (or --accuracy) may avoid it meanwhile");
    }
    for (const RegionCheck& rc : c.regions) {
      if (rc.violations == 0) continue;
      throw ToolError(path, "links." + link.name + ".accuracy_regions",
                      "region \"" + rc.name + "\": " + std::to_string(rc.violations) +
                          " spheres meet it and reach beyond its target accuracy " + Fmt(rc.target_m) + " m (up to " +
                          Fmt(rc.beta_bound_m) +
                          " m); no image written. This is a defect of the sphere cover, not of the file: please "
                          "report it with this machine file");
    }
    ImageLink il;
    il.name = link.name;
    il.mode = link.mode;
    il.spheres = c.spheres;
    g.links.push_back(std::move(il));
    LinkReport r;
    r.name = link.name;
    r.mode = link.mode;
    r.sphere_count = c.spheres.size();
    r.beta_m = c.beta_bound_m;
    r.beta_sampled_m = c.beta_sampled_m;
    r.coverage_gap_m = c.coverage_gap_m;
    r.samples = c.samples;
    r.certificate_cells = c.certificate_cells;
    r.uncovered_cells = c.uncovered_cells;
    r.fallback_spheres = c.fallback_spheres;
    r.regions = c.regions;
    g.beta_max_m = std::max(g.beta_max_m, r.beta_m);
    g.reports.push_back(r);
  }
  if (progress) std::fprintf(stderr, "machine %s: %zu spheres in total\n", d.name.c_str(), g.TotalSpheres());
  return g;
}

}  // namespace tools::machine
