// A small test bench for FilterCommand: a map (analytic or hand-built),
// links of spheres with poses, and one call with TranslateOneLink.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <utility>
#include <vector>

#include "core/filter/filter.hpp"
#include "host_tests/reference/analytic_scene.hpp"

namespace filter_test {

// Most tests use ρ = 10 cm and δ = 1 cm over a 4 m cube at the origin, so a
// voxel centre is at (i + 0.5) * 10 cm and hd = 86603 µm.
inline constexpr std::int32_t kRho = 100000;
inline constexpr std::int32_t kStep = 10000;
inline constexpr std::uint16_t kN = 40;

inline core::VoxelGridGeometry StandardGrid() { return {kN, kN, kN, {0, 0, 0}, kRho, kStep}; }

// Metres to µm, exactly for the decimal positions the tests use.
inline std::int32_t M(double metres) { return static_cast<std::int32_t>(metres * 1e6 + (metres >= 0 ? 0.5 : -0.5)); }
inline core::Vec3Um PointM(double x, double y, double z) { return {M(x), M(y), M(z)}; }

struct Link {
  std::vector<core::SphereUm> spheres;
  core::LinkMode mode;
  core::PoseUm pose;
};

class Rig {
 public:
  explicit Rig(ref::OwnedMap map) : map_(std::move(map)), view_(map_.View()) {}
  Rig(const Rig&) = delete;  // view_ points into map_
  Rig& operator=(const Rig&) = delete;

  // A link whose frame sits at `origin_um` (identity rotation).
  std::uint32_t AddLink(std::vector<core::SphereUm> spheres, core::LinkMode mode, core::Vec3Um origin_um) {
    links_.push_back({std::move(spheres), mode, {core::kIdentityQ30, origin_um}});
    return static_cast<std::uint32_t>(links_.size() - 1);
  }

  core::ManipulatorModel Model() const {
    core::ManipulatorModel m{};
    for (std::size_t l = 0; l < links_.size(); ++l) {
      m.links[l] = {links_[l].spheres.data(), static_cast<std::uint32_t>(links_[l].spheres.size()), links_[l].mode};
    }
    m.link_count = static_cast<std::uint32_t>(links_.size());
    return m;
  }

  // Always kMaxLinks entries (the unused ones identity), so that no
  // compiler sees a pose array shorter than the core's loops' bound.
  std::vector<core::PoseUm> Poses() const {
    std::vector<core::PoseUm> p(core::kMaxLinks, core::kIdentityPose);
    for (std::size_t l = 0; l < links_.size(); ++l) p[l] = links_[l].pose;
    return p;
  }

  core::FilterResult Filter(const core::Vec3Um& command_um, std::int32_t k_um, std::uint32_t link) {
    const core::ManipulatorModel model = Model();
    const std::vector<core::PoseUm> poses = Poses();
    const core::TranslateOneLink translate{poses.data(), model.link_count, link};
    auto motion = [&](const core::Vec3Um& t, core::Attitude a, core::PoseUm* out) {
      return (!reachable_ || reachable_(t)) && translate(t, a, out);
    };
    core::PoseProvider provider(motion);
    core::ClearanceEvaluator clearance(view_, model, core::ClearancePath::kExact);
    for (const core::CapsuleUm& c : utilities_) clearance.AddUtility(c);
    return core::FilterCommand(clearance, poses.data(), command_um, {k_um, link, slide_}, provider, workspace_);
  }

  // A buried utility, sticky for every link, for later Filter() calls.
  void AddUtility(const core::CapsuleUm& capsule) { utilities_.push_back(capsule); }

  // The translations the machine can make, for later Filter() calls: a joint
  // at its limit makes the others unreachable (all by default).
  void SetReachable(std::function<bool(const core::Vec3Um&)> reachable) { reachable_ = std::move(reachable); }

  // The slide rule of later Filter() calls (the paper's Λ by default).
  void SetSlideRule(core::SlideRule slide) { slide_ = slide; }

  // Moves a link by what the filter passed, as the machine would.
  void Move(std::uint32_t link, const core::Vec3Um& delta_um) {
    links_[link].pose.translation_um = core::Add(links_[link].pose.translation_um, delta_um);
  }

  const core::VoxelMapView& map() const { return view_; }
  std::vector<Link>& links() { return links_; }
  core::FilterWorkspace& workspace() { return workspace_; }

 private:
  ref::OwnedMap map_;
  core::VoxelMapView view_;
  std::vector<Link> links_;
  core::FilterWorkspace workspace_{};
  core::SlideRule slide_ = core::SlideRule::kPaperMask;
  std::vector<core::CapsuleUm> utilities_;
  std::function<bool(const core::Vec3Um&)> reachable_;
};

// The random scenes of the property tests, on the standard grid: three
// balls of 0.2 to 0.6 m anywhere in its middle 3 m.
inline ref::Scene RandomBalls(std::mt19937_64& rng) {
  ref::Scene scene;
  for (int b = 0; b < 3; ++b) {
    const double x = 0.5e6 + static_cast<double>(rng() % 3000000), y = 0.5e6 + static_cast<double>(rng() % 3000000),
                 z = 0.5e6 + static_cast<double>(rng() % 3000000);
    scene.Add(ref::Ball{{x, y, z}, 2.0e5 + static_cast<double>(rng() % 400000)});
  }
  return scene;
}

// 1 .. max_count spheres of 2 to 8 cm within 15 cm of a link's frame.
inline std::vector<core::SphereUm> RandomSpheres(std::mt19937_64& rng, std::uint64_t max_count) {
  std::vector<core::SphereUm> spheres(1 + rng() % max_count);
  for (auto& s : spheres) {
    s = {{static_cast<std::int32_t>(rng() % 300001) - 150000, static_cast<std::int32_t>(rng() % 300001) - 150000,
          static_cast<std::int32_t>(rng() % 300001) - 150000},
         static_cast<std::int32_t>(20000 + rng() % 60000)};
  }
  return spheres;
}

// A link frame anywhere in the grid's middle 3 m.
inline core::Vec3Um RandomOrigin(std::mt19937_64& rng) {
  return {static_cast<std::int32_t>(500000 + rng() % 3000000), static_cast<std::int32_t>(500000 + rng() % 3000000),
          static_cast<std::int32_t>(500000 + rng() % 3000000)};
}

inline ref::OwnedMap HandBuiltMap(const core::VoxelGridGeometry& g, std::uint8_t fill) {
  return {g, std::vector<std::uint8_t>(std::size_t{g.nx} * g.ny * g.nz, fill)};
}

inline std::uint8_t& CodeRef(ref::OwnedMap& m, std::uint32_t i, std::uint32_t j, std::uint32_t k) {
  return m.codes[i + std::size_t{m.geometry.nx} * (j + std::size_t{m.geometry.ny} * k)];
}

}  // namespace filter_test
