// stickslip-survey-site-gen [--reference] OUT_DIR: writes a synthetic survey
// site in UTM 33N from a GeoTIFF DEM (through GDAL), a LandXML design
// trench, two STL meshes, a LAS scan and a CSV of pipes, all but the meshes
// in survey coordinates. The files are written from their specifications,
// not through tools/site.
//   default:      the scale benchmark's site (docs/performance.md, "Survey
//                 site at scale"): 60 x 60 x 15 m at 10 cm, 5.4e7 voxels;
//   --reference:  tools/reference/sites/survey/, small enough to commit: 20 x
//                 20 x 14 m at 15 cm, the paper-trench dig on a design surface.
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "tools/common/mesh.hpp"
#include "tools/common/mesh_stl_io.hpp"

namespace {

constexpr double kE0 = 512345.5, kN0 = 5398765.25, kZ0 = 231.0;  // the site frame's origin
constexpr double kPi = 3.14159265358979323846;

// What differs between the benchmark's site and the reference one.
struct Params {
  bool reference = false;
  double half_m = 30;    // the map spans ±half_m around the origin
  int dem_pixels = 240;  // a side
  double design_x0 = -10, design_x1 = 10, design_step = 0.25;
  double trench_half_width = 1.0, trench_depth = 2.0;
  double side_slope = 1;  // rise per run of the trench's sides
  double skim_m = 0.2;    // the design beside the trench, below the ground
  int torus_u = 64, torus_v = 32;
  int scan_columns = 1000, scan_rows = 100;  // at 4 cm
};

Params ReferenceParams() {
  Params p;
  p.reference = true;
  p.half_m = 10;
  p.dem_pixels = 40;  // 0.5 m pixels
  p.design_x0 = 4.5;
  p.design_x1 = 9;
  p.design_step = 0.5;
  p.trench_half_width = 1.5;  // the paper trench: 3 m wide, 1.5 m deep
  p.trench_depth = 1.5;
  p.side_slope = 4;  // near-vertical walls, as the paper's trench stencil
  p.skim_m = 0;
  p.torus_u = 16;
  p.torus_v = 8;
  p.scan_columns = 100;
  p.scan_rows = 25;
  return p;
}

bool g_flat = false;  // the reference site: gentler ground, so the paper's trench dig fits it
double Ground(double x, double y) {
  if (g_flat) return 0.05 * std::sin(x / 3.0) + 0.05 * std::cos(y / 4.0);
  return 0.6 * std::sin(x / 7.0) + 0.4 * std::cos(y / 5.0) + 0.01 * x;
}

bool WriteDem(const std::string& path, const Params& prm) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  const int n = prm.dem_pixels;
  const double h = prm.half_m, px = 2 * h / n;
  GDALDataset* ds = drv ? drv->Create(path.c_str(), n, n, 1, GDT_Float32, nullptr) : nullptr;
  if (!ds) return false;
  double gt[6] = {kE0 - h, px, 0, kN0 + h, 0, -px};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(32633);
  ds->SetSpatialRef(&srs);
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(-9999);
  const auto un = static_cast<std::size_t>(n);
  std::vector<float> v(un * un);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double x = -h + px * (c + 0.5), y = h - px * (r + 0.5);
      v[static_cast<std::size_t>(r) * un + static_cast<std::size_t>(c)] = static_cast<float>(kZ0 + Ground(x, y));
    }
  v[un * 3 + 5] = -9999;  // a survey gap: filled conservatively by the site file's "nodata"
  const bool ok = band->RasterIO(GF_Write, 0, 0, n, n, v.data(), n, n, GDT_Float32, 0, 0) == CE_None;
  GDALClose(ds);
  return ok;
}

// The design: a trench with 1:1 sides and a flat floor, as a regular TIN.
bool WriteDesign(const std::string& path, const Params& prm) {
  std::ofstream out(path);
  out << "<?xml version=\"1.0\"?>\n<LandXML xmlns=\"http://www.landxml.org/schema/LandXML-1.2\">\n"
      << "<Units><Metric linearUnit=\"meter\"/></Units>\n<CoordinateSystem epsgCode=\"32633\"/>\n"
      << "<Surfaces><Surface name=\"trench design\"><Definition surfType=\"TIN\">\n<Pnts>\n";
  const double y_half = prm.trench_half_width + prm.trench_depth + 1;
  const int nx = static_cast<int>(std::lround((prm.design_x1 - prm.design_x0) / prm.design_step)) + 1;
  const int ny = static_cast<int>(std::lround(2 * y_half / prm.design_step)) + 1;
  char line[128];
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = prm.design_x0 + prm.design_step * i, y = -y_half + prm.design_step * j;
      const double floor = -prm.trench_depth + prm.side_slope * std::max(0.0, std::fabs(y) - prm.trench_half_width);
      const double z = std::min(Ground(x, y) - prm.skim_m, floor);
      std::snprintf(line, sizeof line, "<P id=\"%d\">%.3f %.3f %.3f</P>\n", j * nx + i + 1, kN0 + y, kE0 + x, kZ0 + z);
      out << line;
    }
  out << "</Pnts>\n<Faces>\n";
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i + 1, b = a + 1, c = a + nx + 1, d = a + nx;
      out << "<F>" << a << " " << b << " " << c << "</F>\n<F>" << a << " " << c << " " << d << "</F>\n";
    }
  out << "</Faces>\n</Definition></Surface></Surfaces>\n</LandXML>\n";
  return static_cast<bool>(out);
}

// A closed torus (a tank, a pipe bend): 64 x 32 quads.
tools::mesh::Mesh Torus(double big, double small, const tools::Vec3& at, int nu, int nv) {
  tools::mesh::Mesh m;
  auto p = [&](int i, int j) {
    const double u = 2 * kPi * i / nu, v = 2 * kPi * j / nv;
    return at + tools::Vec3{(big + small * std::cos(v)) * std::cos(u), (big + small * std::cos(v)) * std::sin(u),
                            small * std::sin(v)};
  };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({p(i, j), p(i + 1, j), p(i + 1, j + 1)});
      m.triangles.push_back({p(i, j), p(i + 1, j + 1), p(i, j + 1)});
    }
  return m;
}

tools::mesh::Mesh Box(const tools::Vec3& lo, const tools::Vec3& hi) {
  auto c = [&](int i) { return tools::Vec3{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z}; };
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  tools::mesh::Mesh m;
  for (const auto& f : faces) {
    m.triangles.push_back({c(f[0]), c(f[1]), c(f[2])});
    m.triangles.push_back({c(f[0]), c(f[2]), c(f[3])});
  }
  return m;
}

bool WriteBytes(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  return static_cast<bool>(out);
}

template <typename T>
void Put(std::vector<std::uint8_t>& b, std::size_t at, T v) {
  std::memcpy(b.data() + at, &v, sizeof v);
}

// A LAS 1.4 scan, point format 6 (30 bytes): a retaining wall south of the
// machine scanned at 4 cm with 5 mm noise (benchmark: 40 x 4 m, 100,000
// points).
bool WriteScan(const std::string& path, const Params& prm) {
  const std::size_t header = 375, rec = 30;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 0.005);
  std::vector<std::array<std::int32_t, 3>> pts;
  const double wall_y = prm.reference ? -8 : -22, x0 = prm.reference ? -2 : -20;
  for (int i = 0; i < prm.scan_columns; ++i)
    for (int k = 0; k < prm.scan_rows; ++k) {
      const double x = x0 + 0.04 * i, y = wall_y + noise(rng), z = Ground(x, wall_y) + 0.04 * k;
      pts.push_back({static_cast<std::int32_t>(std::lround((kE0 + x - 512000) * 1000)),
                     static_cast<std::int32_t>(std::lround((kN0 + y - 5398000) * 1000)),
                     static_cast<std::int32_t>(std::lround((kZ0 + z - 200) * 1000))});
    }
  std::vector<std::uint8_t> b(header + pts.size() * rec, 0);
  std::memcpy(b.data(), "LASF", 4);
  Put<std::uint8_t>(b, 24, 1);
  Put<std::uint8_t>(b, 25, 4);
  Put<std::uint16_t>(b, 94, static_cast<std::uint16_t>(header));
  Put<std::uint32_t>(b, 96, static_cast<std::uint32_t>(header));
  Put<std::uint8_t>(b, 104, 6);
  Put<std::uint16_t>(b, 105, static_cast<std::uint16_t>(rec));
  const double scale = 0.001, offset[3] = {512000, 5398000, 200};
  for (std::size_t a = 0; a < 3; ++a) {
    Put<double>(b, 131 + 8 * a, scale);
    Put<double>(b, 155 + 8 * a, offset[a]);
  }
  Put<std::uint64_t>(b, 247, pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) std::memcpy(b.data() + header + i * rec, pts[i].data(), 12);
  return WriteBytes(path, b);
}

// Two buried pipes, survey coordinates, in a CSV.
bool WritePipes(const std::string& path, const Params& prm) {
  std::ofstream out(path);
  const double s = prm.half_m / 10;
  char line[160];
  out << "run,easting,northing,elevation,radius\n";
  const double water[3][2] = {{-9 * s, 3 * s}, {-2 * s, 4 * s}, {9 * s, 4 * s}};
  for (const auto& p : water) {
    std::snprintf(line, sizeof line, "water,%.3f,%.3f,%.3f,0.25\n", kE0 + p[0], kN0 + p[1],
                  kZ0 + Ground(p[0], p[1]) - 1.2);
    out << line;
  }
  const double gas[2][2] = {{-3 * s, -9 * s}, {-4 * s, 9 * s}};
  for (const auto& p : gas) {
    std::snprintf(line, sizeof line, "gas,%.3f,%.3f,%.3f,0.15\n", kE0 + p[0], kN0 + p[1],
                  kZ0 + Ground(p[0], p[1]) - 0.9);
    out << line;
  }
  return static_cast<bool>(out);
}

std::string SiteJson(const Params& prm) {
  if (prm.reference) {
    return std::string("{\n  \"format\": \"stickslip-site/1\",\n  \"name\": \"survey-trench\",\n") +
           "  \"description\": \"The reference survey site (stickslip-survey-site-gen --reference): a DEM in UTM 33N, "
           "the paper's trench as a LandXML design surface in front of the machine, a tank and a hut as STL, a scanned "
           "wall as LAS and two buried pipes as CSV.\",\n" +
           "  \"site_frame\": {\"origin\": [512345.500, 5398765.250, 231.000], \"crs\": \"EPSG:32633\"},\n" +
           "  \"grid\": {\"origin\": [-10, -10, -5], \"extent\": [20, 20, 14], \"voxel\": 0.15, \"code_step\": "
           "0.016},\n" +
           "  \"machine\": {\"position\": [0, 0, 0], \"heading_deg\": 0},\n  \"suggested_k\": 0.1,\n" +
           "  \"soil\": {\"heightfield\": \"dem.tif\", \"nodata\": \"highest\"},\n  \"obstacles\": [\n" +
           "    {\"type\": \"design_surface\", \"name\": \"trench design\", \"file\": \"design.xml\", \"thickness\": "
           "0.6},\n" +
           "    {\"type\": \"mesh\", \"name\": \"tank\", \"file\": \"tank.stl\"},\n" +
           "    {\"type\": \"mesh\", \"name\": \"hut\", \"file\": \"hut.stl\"},\n" +
           "    {\"type\": \"point_cloud\", \"name\": \"wall scan\", \"file\": \"scan.las\", \"radius\": 0.05},\n" +
           "    {\"type\": \"pipe\", \"name\": \"utilities\", \"file\": \"pipes.csv\"}\n  ]\n}\n";
  }
  char origin[128];
  std::snprintf(origin, sizeof origin, "[%.3f, %.3f, %.3f]", kE0, kN0, kZ0);
  return std::string("{\n  \"format\": \"stickslip-site/1\",\n  \"name\": \"survey-60m\",\n") +
         "  \"description\": \"Synthetic survey site for the scale benchmark (stickslip-survey-site-gen).\",\n" +
         "  \"site_frame\": {\"origin\": " + origin + ", \"crs\": \"EPSG:32633\"},\n" +
         "  \"grid\": {\"origin\": [-30, -30, -7.5], \"extent\": [60, 60, 15], \"voxel\": 0.1},\n" +
         "  \"machine\": {\"position\": [0, -6, 0]},\n" +
         "  \"soil\": {\"heightfield\": \"dem.tif\", \"nodata\": \"highest\"},\n  \"obstacles\": [\n" +
         "    {\"type\": \"heightfield\", \"name\": \"terrain\", \"file\": \"dem.tif\", \"nodata\": \"highest\", " +
         "\"bottom_z\": -7},\n" +
         "    {\"type\": \"design_surface\", \"name\": \"trench\", \"file\": \"design.xml\", \"thickness\": 1},\n" +
         "    {\"type\": \"mesh\", \"name\": \"tank\", \"file\": \"tank.stl\"},\n" +
         "    {\"type\": \"mesh\", \"name\": \"hut\", \"file\": \"hut.stl\"},\n" +
         "    {\"type\": \"point_cloud\", \"name\": \"wall scan\", \"file\": \"scan.las\", \"radius\": 0.05},\n" +
         "    {\"type\": \"pipe\", \"name\": \"utilities\", \"file\": \"pipes.csv\"}\n" + "  ]\n}\n";
}

}  // namespace

int main(int argc, char** argv) {
  const bool reference = argc == 3 && std::string(argv[1]) == "--reference";
  if (argc != 2 && !reference) {
    std::fprintf(stderr, "usage: stickslip-survey-site-gen [--reference] OUT_DIR\n");
    return 2;
  }
  const Params prm = reference ? ReferenceParams() : Params{};
  g_flat = reference;
  const std::string dir = argv[argc - 1];
  std::filesystem::create_directories(dir);
  const double s = prm.half_m / 30;  // the meshes' places scale with the map
  bool ok = WriteDem(dir + "/dem.tif", prm) && WriteDesign(dir + "/design.xml", prm);
  ok = ok && WriteBytes(dir + "/tank.stl",
                        tools::mesh::BinaryStl(Torus(3 * s, 1.2 * s,
                                                     reference ? tools::Vec3{-5, -4, 0.5} : tools::Vec3{15, 15, 1.5},
                                                     prm.torus_u, prm.torus_v)));
  ok = ok && WriteBytes(dir + "/hut.stl", tools::mesh::BinaryStl(Box({-22 * s, 14 * s, 0}, {-16 * s, 22 * s, 5 * s})));
  ok = ok && WriteScan(dir + "/scan.las", prm) && WritePipes(dir + "/pipes.csv", prm);
  std::ofstream(dir + "/site.json") << SiteJson(prm);
  if (!ok) {
    std::fprintf(stderr, "stickslip-survey-site-gen: could not write the files in %s\n", dir.c_str());
    return 1;
  }
  std::printf("%s/site.json\n", dir.c_str());
  return 0;
}
