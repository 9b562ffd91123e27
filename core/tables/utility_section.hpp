// The utilities' section of a table image (image_format.hpp), for
// ParseTablesImage and UtilityCapsuleAt: not a public header.
#pragma once

#include <cstdint>

#include "core/clearance/utility_clearance.hpp"
#include "core/tables/tables_view.hpp"

namespace core {

// One utility record as written: ends and radius, not checked.
CapsuleUm DecodeUtilityRecord(const std::uint8_t* record);

// Checks the `count` records at section_offset (the section already
// checked to lie inside the image): every capsule in range (CapsuleInRange),
// its reserved word 0. Returns kNone, or kBadUtility with `at` the refused
// record's offset (its reserved word's for that fault).
ImageFault ReadUtilitySection(const std::uint8_t* img, std::uint32_t section_offset, std::uint32_t count,
                              std::uint32_t& at);

}  // namespace core
