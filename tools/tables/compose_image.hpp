// The one place that turns a site's map and a machine's sphere model into
// the table image's contents: the site places the machine (method §4: the
// base frame on the ground), k comes from the site or else the machine.
// Used by `stickslip-tables build` and by the benchmarks, so both measure
// the same tables.
#pragma once

#include "tools/machine/machine_model.hpp"
#include "tools/site/site.hpp"
#include "tools/tables/image_writer.hpp"

namespace tools {

ImageContents ComposeImage(const site::Site& site, const site::SiteMap& map, const machine::GeneratedMachine& machine);

// The binary angle of a heading in radians, wrapped to one turn.
core::BinaryAngle AngleFromRadians(double rad);

}  // namespace tools
