// The manipulator as spheres (method §2, "spherical model"): per link, a const
// table of spheres in the link's own frame, and the link's filter mode.
#pragma once

#include <cstdint>

#include "core/fixed/length.hpp"

namespace core {

// Compile-time capacities: the firmware's buffers are sized by these, and a
// table image that exceeds them is refused with kResourceExhausted.
inline constexpr std::uint32_t kMaxLinks = 8;
inline constexpr std::uint32_t kMaxSpheres = 2048;
inline constexpr std::int32_t kMaxSphereRadiusUm = 5 * kUmPerM;

struct SphereUm {
  Vec3Um centre_um;  // in the link frame
  std::int32_t radius_um;
};

enum class LinkMode : std::uint8_t {
  kSticky = 0,    // method §3.1: stop before k
  kSlippery = 1,  // method §3.2: remove only the components into the obstacle
};

struct LinkModel {
  const SphereUm* spheres;
  std::uint32_t sphere_count;
  LinkMode mode;
};

// All links of the manipulator; link i's spheres are posed by link i's pose.
struct ManipulatorModel {
  LinkModel links[kMaxLinks];
  std::uint32_t link_count;  // as stored; LinkCount() is what may be indexed

  // The links that exist: link_count, but never more than links[] holds. The
  // parser refuses more (kCapacity); a model built by hand may still claim
  // more, and every loop over links goes to LinkCount() so that none reads
  // past the array.
  constexpr std::uint32_t LinkCount() const { return link_count < kMaxLinks ? link_count : kMaxLinks; }

  constexpr std::uint32_t TotalSpheres() const {
    std::uint32_t n = 0;
    for (std::uint32_t l = 0; l < LinkCount(); ++l) n += links[l].sphere_count;
    return n;
  }
};

}  // namespace core
