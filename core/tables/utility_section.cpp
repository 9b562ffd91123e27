#include "core/tables/utility_section.hpp"

#include "core/tables/image_format.hpp"

namespace core {

CapsuleUm DecodeUtilityRecord(const std::uint8_t* rec) {
  using image::ReadI32;
  return {{ReadI32(rec), ReadI32(rec + 4), ReadI32(rec + 8)},
          {ReadI32(rec + 12), ReadI32(rec + 16), ReadI32(rec + 20)},
          ReadI32(rec + 24)};
}

ImageFault ReadUtilitySection(const std::uint8_t* img, std::uint32_t section_offset, std::uint32_t count,
                              std::uint32_t& at) {
  for (std::uint32_t i = 0; i < count; ++i) {  // count <= kMaxUtilityCapsules: checked with the sections
    const std::uint32_t record = section_offset + i * image::kUtilityRecordBytes;
    if (!CapsuleInRange(DecodeUtilityRecord(img + record))) {
      at = record;
      return ImageFault::kBadUtility;
    }
    if (image::ReadU32(img + record + 28) != 0) {
      at = record + 28;
      return ImageFault::kBadUtility;
    }
  }
  return ImageFault::kNone;
}

}  // namespace core
