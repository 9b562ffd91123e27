#include "tools/site/site_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "tools/common/tool_error.hpp"
#include "tools/site/grid_files.hpp"
#include "tools/site/landxml_files.hpp"
#include "tools/site/las_files.hpp"
#include "tools/site/pipe_files.hpp"
#include "tools/site/raster_files.hpp"

namespace tools::site::detail {
namespace {

std::string Extension(const std::string& file) {
  std::string e = std::filesystem::path(file).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

NodataPolicy ReadNodata(const JsonReader& r) {
  NodataPolicy p;
  if (!r.Has("nodata")) return p;
  if (r.node()["nodata"].is_number()) {
    p.mode = NodataPolicy::Mode::kValue;
    p.value_m = r.Number("nodata", -kMaxDataCoordM, kMaxDataCoordM);
    return p;
  }
  p.mode = r.Choice("nodata", {"refuse", "highest"}) == "highest" ? NodataPolicy::Mode::kHighest
                                                                  : NodataPolicy::Mode::kRefuse;
  return p;
}

void CheckCrs(const InputContext& ctx, const std::string& file_crs, const std::string& file, const char* where) {
  const std::string found = RequireSiteCrs(ctx.frame, file_crs, file, where);
  if (!file_crs.empty()) RequireMetricCrs(file_crs, file, where);
  ctx.notes.push_back(file + ": CRS " + found);
}

}  // namespace

SiteFrame ReadSiteFrame(const JsonReader& r) {
  r.RequireKeys({"origin", "crs"});
  SiteFrame f;
  f.given = true;
  double o[3];
  r.NumberArray("origin", o, 3, -kMaxSurveyCoordM, kMaxSurveyCoordM);
  f.origin_m = {o[0], o[1], o[2]};
  if (r.Has("crs")) {
    f.crs = r.String("crs");
    f.crs_name = CrsName(f.crs, r.file(), r.path() + ".crs");
    RequireMetricCrs(f.crs, r.file(), r.path() + ".crs");
  }
  return f;
}

Vec3 SurveyOrigin(const JsonReader& r, const SiteFrame& frame) {
  const std::string f = r.ChoiceOr("frame", frame.given ? "survey" : "local", {"survey", "local"});
  if (f == "local") return {};
  if (!frame.given) r.Fail("frame", "\"survey\" needs a site_frame at the top level (the survey origin)");
  return frame.origin_m;
}

HeightGrid ReadSurfaceGrid(const JsonReader& r, const std::string& file, InputContext& ctx) {
  const Vec3 origin = SurveyOrigin(r, ctx.frame);
  const NodataPolicy nodata = ReadNodata(r);
  HeightGrid g;
  if (Extension(file) == ".asc") {
    if (r.Has("band")) r.Fail("band", "an ESRI ASCII grid has one band");
    GridReadOptions options{origin, nodata.mode != NodataPolicy::Mode::kRefuse};
    g = LoadAscGrid(file, ctx.max_bytes, options);
  } else {
    RasterRequest req;
    req.band = static_cast<int>(r.IntegerOr("band", 1, 1, 65535));
    req.survey = origin.x != 0 || origin.y != 0 || origin.z != 0;
    req.frame = &ctx.frame;
    req.max_bytes = ctx.max_bytes;
    std::string crs;
    g = LoadRasterGrid(file, req, &crs);
    ctx.notes.push_back(file + ": CRS " + crs);
  }
  const std::string done = ApplyNodata(g, nodata, file);
  if (!done.empty()) ctx.notes.push_back(file + ": " + done);
  ctx.bytes_used += kAscBytesPerSample * static_cast<double>(g.heights.size());
  return g;
}

std::vector<Vec3> ReadScanPoints(const JsonReader& r, const std::string& file, double scale, InputContext& ctx) {
  const Vec3 origin = SurveyOrigin(r, ctx.frame);
  const std::string ext = Extension(file);
  std::vector<Vec3> pts;
  if (ext == ".laz") {
    throw ToolError(file, "",
                    "LAZ (compressed LAS) is not read: decompress it first (laszip -i in.laz -o out.las, "
                    "or pdal translate in.laz out.las)");
  }
  if (ext == ".las") {
    if (scale != 1.0) r.Fail("scale", "a LAS file carries its own scale factors; leave scale out");
    LasCloud cloud = LoadLas(file, ctx.max_bytes, origin);
    CheckCrs(ctx, cloud.crs, file, "CRS (VLR)");
    pts = std::move(cloud.points);
  } else {
    pts = LoadXyzPoints(file, scale, ctx.max_bytes, origin);
  }
  ctx.bytes_used += kXyzBytesPerPoint * static_cast<double>(pts.size());
  return pts;
}

std::unique_ptr<Obstacle> ReadDesignSurface(const JsonReader& r, const std::string& file, InputContext& ctx) {
  const Vec3 origin = SurveyOrigin(r, ctx.frame);
  const std::string surface = r.StringOr("surface", "");
  const double thickness = r.NumberOr("thickness", 1.0, 0.01, 100);
  LandXmlSurface s = LoadLandXmlSurface(file, surface, origin, ctx.max_bytes);
  CheckCrs(ctx, s.crs, file, "CoordinateSystem");
  if (s.hidden_faces > 0) {
    ctx.notes.push_back(file + ": " + std::to_string(s.hidden_faces) + " invisible face(s) (holes) left out");
  }
  ctx.bytes_used += kTinBytesPerFace * static_cast<double>(s.tin.faces.size());
  return MakeDesignSurface(s.tin, thickness);
}

std::unique_ptr<Obstacle> ReadPipe(const JsonReader& r, const std::string& file, InputContext& ctx) {
  const Vec3 origin = SurveyOrigin(r, ctx.frame);
  const double radius = r.NumberOr("radius", 0.0, kMinPipeRadiusM, kMaxPipeRadiusM);
  std::vector<PipeRun> runs;
  if (!file.empty()) {
    if (r.Has("points")) r.Fail("points", "give either file or points, not both");
    const std::string ext = Extension(file);
    if (ext == ".xml" || ext == ".landxml") {
      if (r.Has("radius")) r.Fail("radius", "a LandXML pipe network gives each pipe's diameter; leave radius out");
      std::string crs;
      runs = LoadLandXmlPipes(file, origin, ctx.max_bytes, &crs);
      CheckCrs(ctx, crs, file, "CoordinateSystem");
    } else {
      runs = LoadPipeCsv(file, radius, origin, ctx.max_bytes);
    }
  } else {
    if (!r.Has("radius")) r.Fail("radius", "required: the pipe's outer radius in metres");
    const JsonReader pts = r.Array("points");
    if (pts.Size() < 2) pts.Fail("expected at least 2 points [x, y, z]");
    const double bound = origin.x != 0 || origin.y != 0 ? kMaxSurveyCoordM : kMaxDataCoordM;
    PipeRun run;
    run.radius_m = radius;
    for (std::size_t i = 0; i < pts.Size(); ++i) {
      const JsonReader p = pts.At(i);
      if (p.Size() != 3) p.Fail("expected [x, y, z]");
      const Vec3 v =
          Vec3{p.NumberAt(0, -bound, bound), p.NumberAt(1, -bound, bound), p.NumberAt(2, -bound, bound)} - origin;
      if (!(std::fabs(v.x) <= kMaxDataCoordM && std::fabs(v.y) <= kMaxDataCoordM && std::fabs(v.z) <= kMaxDataCoordM)) {
        p.Fail("the point lies beyond ±10000 m of the site's origin");
      }
      run.points.push_back(v);
    }
    runs.push_back(std::move(run));
  }
  return MakePipe(std::move(runs));
}

}  // namespace tools::site::detail
