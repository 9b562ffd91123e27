// STL input (binary and ASCII, strict, with located errors) and output.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/common/mesh_types.hpp"

namespace tools::mesh {

// Binary or ASCII STL, told apart by content, not by the "solid" prefix
// alone. Throws ToolError naming the file, and the line (ASCII) or the
// triangle index / byte offset (binary), for a missing, empty, malformed or
// truncated file (a binary triangle count that disagrees with the size), or
// non-finite or out-of-range coordinates. `scale` converts file units to
// metres; `origin_m` (a survey origin, in the file's axes) is then
// subtracted, in double precision, before the range check. The mesh's
// coordinate_error_m bounds what those roundings moved.
Mesh LoadStl(const std::string& path, double scale = 1.0, const Vec3& origin_m = {});

// Parses STL bytes already in memory; `source` names them in messages.
Mesh ParseStl(const std::vector<std::uint8_t>& bytes, const std::string& source, double scale = 1.0,
              const Vec3& origin_m = {});

// Writers, for test data and for tools that export geometry. Binary STL
// stores float32: coordinates that are not exactly representable move by up
// to 6e-8 relative.
std::vector<std::uint8_t> BinaryStl(const Mesh& mesh, const std::string& header = "stickslip");
std::string AsciiStl(const Mesh& mesh, const std::string& name = "stickslip");

}  // namespace tools::mesh
