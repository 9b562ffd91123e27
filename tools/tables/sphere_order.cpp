#include "tools/tables/sphere_order.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>

#include "tools/common/tool_error.hpp"

namespace tools {
namespace {

std::int32_t Coord(const core::SphereUm& s, int axis) {
  return axis == 0 ? s.centre_um.x : (axis == 1 ? s.centre_um.y : s.centre_um.z);
}

// Orders idx[begin, end) in place.
void Split(const std::vector<core::SphereUm>& spheres, std::vector<std::size_t>& idx, std::size_t begin,
           std::size_t end, std::size_t leaf) {
  const std::size_t n = end - begin;
  if (n <= leaf) {
    std::sort(idx.begin() + static_cast<std::ptrdiff_t>(begin), idx.begin() + static_cast<std::ptrdiff_t>(end));
    return;
  }
  int axis = 0;
  std::int64_t widest = -1;
  for (int a = 0; a < 3; ++a) {
    std::int64_t lo = INT64_MAX, hi = INT64_MIN;
    for (std::size_t i = begin; i < end; ++i) {
      lo = std::min<std::int64_t>(lo, Coord(spheres[idx[i]], a));
      hi = std::max<std::int64_t>(hi, Coord(spheres[idx[i]], a));
    }
    if (hi - lo > widest) {
      widest = hi - lo;
      axis = a;
    }
  }
  const auto first = idx.begin() + static_cast<std::ptrdiff_t>(begin);
  const auto last = idx.begin() + static_cast<std::ptrdiff_t>(end);
  std::sort(first, last, [&](std::size_t a, std::size_t b) {
    const std::int32_t ca = Coord(spheres[a], axis), cb = Coord(spheres[b], axis);
    return ca != cb ? ca < cb : a < b;
  });
  // The multiple of leaf nearest the median, strictly inside (0, n).
  std::size_t cut = (n / 2 + leaf / 2) / leaf * leaf;
  if (cut == 0) cut = leaf;
  if (cut >= n) cut = (n - 1) / leaf * leaf;
  Split(spheres, idx, begin, begin + cut, leaf);
  Split(spheres, idx, begin + cut, end, leaf);
}

}  // namespace

std::vector<core::SphereUm> ClusterOrder(const std::vector<core::SphereUm>& spheres, std::size_t leaf) {
  if (leaf == 0) throw ToolError("", "sphere order", "the cluster size must be at least 1");
  std::vector<std::size_t> idx(spheres.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  Split(spheres, idx, 0, idx.size(), leaf);
  std::vector<core::SphereUm> out;
  out.reserve(spheres.size());
  for (const std::size_t i : idx) out.push_back(spheres[i]);
  return out;
}

}  // namespace tools
