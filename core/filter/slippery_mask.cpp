#include "core/filter/slippery_mask.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {
namespace {

constexpr int Sign(std::int32_t v) { return static_cast<int>(v > 0) - static_cast<int>(v < 0); }

// Two surviving components whose combination collides: the smaller one
// gives way; on a tie the first is kept.
constexpr void KeepLarger(bool& a, bool& b, std::uint32_t abs_a, std::uint32_t abs_b) {
  if (abs_a >= abs_b) {
    b = false;
  } else {
    a = false;
  }
}

// The rule, with lower(x, y, z) reading the neighbour one step along the
// command's sign on each axis whose flag is set and comparing it with the
// voxel itself (counting the read).
template <typename Lower>
[[gnu::always_inline]] inline LambdaMask Mask(const SlipperyCommand& d, Lower lower) {
  const int sx = d.sx, sy = d.sy, sz = d.sz;
  const std::uint32_t ax = d.ax, ay = d.ay, az = d.az;
  // A zero component is "not commanded": λ stays 1 and it adds nothing.
  LambdaMask m;
  // Faces: one component at a time.
  if (sx != 0 && lower(true, false, false)) m.x = false;
  if (sy != 0 && lower(false, true, false)) m.y = false;
  if (sz != 0 && lower(false, false, true)) m.z = false;
  const bool cx = sx != 0 && m.x;
  const bool cy = sy != 0 && m.y;
  const bool cz = sz != 0 && m.z;
  // Edges: two surviving components whose combination collides.
  bool ex = cx, ey = cy, ez = cz;  // still commanded and surviving
  if (ex && ey && lower(true, true, false)) KeepLarger(ex, ey, ax, ay);
  if (ex && ez && lower(true, false, true)) KeepLarger(ex, ez, ax, az);
  if (ey && ez && lower(false, true, true)) KeepLarger(ey, ez, ay, az);
  // The three-component corner.
  if (ex && ey && ez && lower(true, true, true)) {
    if (ax >= ay && ax >= az) {
      ey = false;
      ez = false;
    } else if (ay >= az) {
      ex = false;
      ez = false;
    } else {
      ex = false;
      ey = false;
    }
  }
  if (cx && !ex) m.x = false;
  if (cy && !ey) m.y = false;
  if (cz && !ez) m.z = false;
  return m;
}

}  // namespace

SlipperyCommand PrepareSlippery(const Vec3Um& d) {
  return {Sign(d.x), Sign(d.y), Sign(d.z), fx::AbsU32(d.x), fx::AbsU32(d.y), fx::AbsU32(d.z)};
}

LambdaMask SlipperyMask(const VoxelMapView& map, const VoxelIndex& v_a, const Vec3Um& d, WorkCounter& work) {
  return SlipperyMask(map, v_a, PrepareSlippery(d), work);
}

LambdaMask SlipperyMask(const VoxelMapView& map, const VoxelIndex& v_a, const SlipperyCommand& d, WorkCounter& work) {
  // The reads in a local, added once: nothing reads the counter meanwhile.
  std::uint32_t reads = 1;
  const VoxelGridGeometry& g = map.geometry();
  const std::uint8_t* const codes = map.codes();
  LambdaMask m;
  if (codes != nullptr && v_a.i >= 1 && v_a.j >= 1 && v_a.k >= 1 && v_a.i + 1 < g.nx && v_a.j + 1 < g.ny &&
      v_a.k + 1 < g.nz) {
    // Not on the border (InteriorCentre's test, inline: through its pointer
    // the compiler keeps less in registers here): the steps' offsets once.
    const std::ptrdiff_t stride_y = g.nx;
    const std::ptrdiff_t stride_z = stride_y * g.ny;
    const std::uint8_t* const centre = codes + (v_a.k * stride_z + v_a.j * stride_y + v_a.i);
    const std::ptrdiff_t ox = d.sx, oy = d.sy * stride_y, oz = d.sz * stride_z;
    const std::uint8_t here = *centre;
    m = Mask(d, [&](bool x, bool y, bool z) {
      ++reads;
      return centre[(x ? ox : 0) + (y ? oy : 0) + (z ? oz : 0)] < here;
    });
  } else {
    const VoxelMapView::Neighbourhood around(map, v_a);
    const std::uint8_t here = around.At(0, 0, 0);
    m = Mask(d, [&](bool x, bool y, bool z) {
      ++reads;
      return around.At(x ? d.sx : 0, y ? d.sy : 0, z ? d.sz : 0) < here;
    });
  }
  work.voxel_reads += reads;
  return m;
}

}  // namespace core
