// The site's obstacles and stencils as glTF 2.0 (one JSON file, its buffer
// embedded as a base64 data URI): what the page's three.js GLTFLoader reads,
// and any glTF viewer too. Coordinates are the site's (metres, z up); each
// obstacle is one node named after it, with extras {kind, stencil}.
#pragma once

#include <nlohmann/json.hpp>

#include "tools/site/site.hpp"

namespace tools::station {

// Refuses (ToolError naming the site) a site whose surfaces exceed this many triangles.
inline constexpr std::size_t kMaxGltfTriangles = 2'000'000;

nlohmann::json SiteGltf(const site::Site& site);

}  // namespace tools::station
