#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/filter/filter.hpp"

namespace {

TEST(Smoke, WallRemovesNormalComponent) {
  // 20^3 map at 10 cm, wall at x >= 1.5 m: code = floor(dist / 1 cm).
  constexpr int n = 20;
  static std::uint8_t codes[n * n * n];
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double cx = (i + 0.5) * 0.1;
        const double d = std::max(0.0, 1.5 - cx);
        codes[(k * n + j) * n + i] = static_cast<std::uint8_t>(std::min(255.0, std::floor(d / 0.01)));
      }
  core::VoxelGridGeometry g{n, n, n, {0, 0, 0}, 100000, 10000};
  auto map = core::VoxelMapView::Create(g, codes, sizeof(codes));
  ASSERT_TRUE(map.ok());
  const core::SphereUm sphere{{0, 0, 0}, 50000};
  core::ManipulatorModel model{};
  model.links[0] = {&sphere, 1, core::LinkMode::kSlippery};
  model.link_count = 1;
  core::PoseUm poses[1] = {core::kIdentityPose};
  poses[0].translation_um = {1000000, 1000000, 1000000};
  core::TranslateOneLink motion{poses, 1, 0};
  core::PoseProvider provider(motion);
  core::FilterWorkspace ws{};
  core::ClearanceEvaluator clearance(map.value(), model, core::ClearancePath::kExact);
  const auto r = core::FilterCommand(clearance, poses, {200000, 30000, -30000}, {200000, 0}, provider, ws);
  EXPECT_EQ(r.outcome, core::FilterOutcome::kSlid) << core::FilterOutcomeName(r.outcome);
  EXPECT_EQ(r.command_um, (core::Vec3Um{0, 30000, -30000}));
}

}  // namespace
