// LandXML TIN surfaces (the design surfaces machine-control systems load),
// read with pugixml.
#pragma once

#include <string>
#include <vector>

#include "tools/common/vec3.hpp"
#include "tools/site/grid_files.hpp"
#include "tools/site/obstacles.hpp"

namespace tools::site {

struct LandXmlSurface {
  Tin tin;                       // vertices in metres, in the local frame
  std::string name;              // the Surface's name attribute
  std::string crs;               // "EPSG:n" or WKT from <CoordinateSystem>; empty: none
  std::size_t hidden_faces = 0;  // <F i="1">: invisible faces (holes), left out
};

// Reads <Surface><Definition surfType="TIN"><Pnts><P id="..">N E Z</P>...
// <Faces><F>a b c</F>... Point text is northing, easting, elevation; faces
// refer to point ids. `surface` picks a Surface by name (empty: the file
// must hold exactly one). Linear units from <Units> (metre, millimetre,
// centimetre, foot, US survey foot) convert to metres; then survey_origin_m
// is subtracted, in double precision, and every coordinate must lie within
// ±kMaxDataCoordM. Errors name the file and line. Point and face counts are
// checked against max_bytes before the surface is built.
LandXmlSurface ParseLandXmlSurface(const std::string& text, const std::string& path_for_errors,
                                   const std::string& surface, const Vec3& survey_origin_m = {},
                                   double max_bytes = kUnlimitedBytes);
LandXmlSurface LoadLandXmlSurface(const std::string& path, const std::string& surface, const Vec3& survey_origin_m = {},
                                  double max_bytes = kUnlimitedBytes);

// Gravity pipe networks: <PipeNetworks><PipeNetwork><Structs><Struct
// name=".." elevSump=".."><Center>N E</Center><Invert refPipe=".."
// elev=".."/></Struct>...<Pipes><Pipe name=".." refStart=".." refEnd="..">
// <CircPipe diameter=".."/></Pipe>. Each pipe runs between its structures'
// centres, its invert (the inside bottom) at the structure's <Invert> for
// that pipe, else at the structure's elevSump; the centreline lies a radius
// above the invert. Diameters are in the file's linear unit. A pipe that
// names a missing structure, has no diameter or no elevation is an error
// with its line.
// crs_found: the file's <CoordinateSystem>, as for surfaces.
std::vector<PipeRun> ParseLandXmlPipes(const std::string& text, const std::string& path_for_errors,
                                       const Vec3& survey_origin_m = {}, double max_bytes = kUnlimitedBytes,
                                       std::string* crs_found = nullptr);
std::vector<PipeRun> LoadLandXmlPipes(const std::string& path, const Vec3& survey_origin_m = {},
                                      double max_bytes = kUnlimitedBytes, std::string* crs_found = nullptr);

// Working memory a TIN face costs once loaded (its prism's triangles, the
// search tree and the plan index).
inline constexpr double kTinBytesPerFace = 1200;

}  // namespace tools::site
