// Triangle meshes for the host tools, the whole API: the types, STL input
// and output, whole-mesh geometry and posing, winding-number inside tests
// and the BVH distance queries. Include one part's header to take less.
#pragma once

#include "tools/common/mesh_geometry.hpp"
#include "tools/common/mesh_query.hpp"
#include "tools/common/mesh_stl_io.hpp"
#include "tools/common/mesh_types.hpp"
#include "tools/common/mesh_winding.hpp"
