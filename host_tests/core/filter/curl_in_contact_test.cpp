// Curl in slippery contact (FilterSettings::curl_in_contact): the best slide
// candidate is re-checked first with the command's curl, the teeth held on
// the slide (Attitude::kCurledAtTeeth), then curled in place, then the
// candidates with the attitude held, so the curl is kept exactly when a
// curled machine passes the re-check, and removed alone otherwise.
#include <gtest/gtest.h>

#include <vector>

#include "host_tests/core/filter/filter_rig.hpp"

namespace {

using core::Attitude;
using core::FilterOutcome;
using core::Vec3Um;
using filter_test::PointM;

constexpr std::int32_t kK = 150000;
constexpr std::int32_t kRadius = 50000;

struct Curl {
  bool curl_in_contact;
  Vec3Um heel_offset_um;                     // where the curl moves the second link (the bucket's heel)
  Vec3Um command_um = {100000, 0, -150000};  // down and out
  Vec3Um pin_swing_um = {0, 0, 0};           // how the curl about the pin moves the teeth
};

struct Outcome {
  core::FilterResult result;
  std::vector<Attitude> asked;  // the attitudes the filter asked for, in order
};

// Two links over a floor at z = 1 m: the teeth (link 0, commanded, in
// contact after a step down) and the heel (link 1), which only the curl
// moves. The command has a curl.
Outcome FilterWithCurl(const Curl& c) {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{0, 0, -1}, -1.0e6});  // solid where z <= 1 m
  const ref::OwnedMap map = ref::BuildMap(scene, filter_test::StandardGrid());
  const core::VoxelMapView view = map.View();
  const core::SphereUm teeth[] = {{{0, 0, 0}, kRadius}};
  const core::SphereUm heel[] = {{{0, 0, 0}, kRadius}};
  core::ManipulatorModel model{};
  model.links[0] = {teeth, 1, core::LinkMode::kSlippery};
  model.links[1] = {heel, 1, core::LinkMode::kSticky};
  model.link_count = 2;
  std::vector<core::PoseUm> current(core::kMaxLinks, core::kIdentityPose);
  current[0].translation_um = PointM(2.05, 2.05, 1.35);
  current[1].translation_um = PointM(1.75, 2.05, 1.55);
  Outcome out;
  auto poses = [&](const Vec3Um& t, Attitude attitude, core::PoseUm* p) {
    out.asked.push_back(attitude);
    for (std::uint32_t l = 0; l < core::kMaxLinks; ++l) p[l] = current[l];
    p[0].translation_um = core::Add(current[0].translation_um, t);
    p[1].translation_um = core::Add(current[1].translation_um, t);
    if (attitude != Attitude::kHeld) p[1].translation_um = core::Add(p[1].translation_um, c.heel_offset_um);
    if (attitude == Attitude::kCommanded) p[0].translation_um = core::Add(p[0].translation_um, c.pin_swing_um);
    return true;
  };
  const core::PoseProvider provider(poses);
  core::ClearanceEvaluator clearance(view, model, core::ClearancePath::kCulledMemo);
  core::FilterWorkspace ws{};
  core::FilterProgress progress{};
  core::FilterSettings settings{kK, 0, core::SlideRule::kMaskThenTangent};
  settings.curl_in_contact = c.curl_in_contact;
  out.result = core::FilterCommand(clearance, current.data(), nullptr, c.command_um, settings, provider, ws, progress);
  return out;
}

TEST(CurlInContact, AClearCurledSlideKeepsTheCurl) {
  const Outcome o = FilterWithCurl({true, PointM(0, 0, 0.1)});  // the heel rises: clear
  EXPECT_EQ(o.result.outcome, FilterOutcome::kSlid);
  EXPECT_EQ(o.result.command_um, (Vec3Um{100000, 0, 0}));  // Λ removed the component into the floor
  EXPECT_TRUE(o.result.rotation_passed);
  ASSERT_EQ(o.asked.size(), 2u);
  EXPECT_EQ(o.asked[0], Attitude::kCommanded);      // the candidate
  EXPECT_EQ(o.asked[1], Attitude::kCurledAtTeeth);  // Λ, curled, first
  EXPECT_GE(o.result.accepted.manipulator_um, kK);
}

TEST(CurlInContact, ACurledSlideThatCollidesRemovesTheCurlAlone) {
  const Outcome o = FilterWithCurl({true, PointM(0, 0, -0.4)});  // the heel drops into the floor
  EXPECT_EQ(o.result.outcome, FilterOutcome::kSlid);
  EXPECT_EQ(o.result.command_um, (Vec3Um{100000, 0, 0}));  // the translation kept
  EXPECT_FALSE(o.result.rotation_passed);
  ASSERT_EQ(o.asked.size(), 4u);
  EXPECT_EQ(o.asked[1], Attitude::kCurledAtTeeth);  // on the slide
  EXPECT_EQ(o.asked[2], Attitude::kCurledAtTeeth);  // in place
  EXPECT_EQ(o.asked[3], Attitude::kHeld);
  EXPECT_GE(o.result.accepted.manipulator_um, kK);
}

// A curl alone, no translation: about the pin it would swing the teeth into
// the floor, so the command does not pass; curled at the teeth it does, and
// the slide keeps the curl without moving the teeth.
TEST(CurlInContact, APureCurlInContactTurnsTheBucketWithoutMovingTheTeeth) {
  Curl c{true, PointM(0, 0, 0.1)};
  c.command_um = {0, 0, 0};
  c.pin_swing_um = PointM(0, 0, -0.2);
  const Outcome o = FilterWithCurl(c);
  EXPECT_TRUE(core::IsSlide(o.result.outcome)) << core::FilterOutcomeName(o.result.outcome);
  EXPECT_EQ(o.result.command_um, (Vec3Um{0, 0, 0}));
  EXPECT_TRUE(o.result.rotation_passed);
  ASSERT_GE(o.asked.size(), 2u);
  EXPECT_EQ(o.asked.back(), Attitude::kCurledAtTeeth);
  c.curl_in_contact = false;  // the paper's rule: nothing to slide, the curl removed
  EXPECT_FALSE(core::Moves(FilterWithCurl(c).result.outcome));
}

TEST(CurlInContact, OffTheCurlIsRemovedInContactAsThePaperDoes) {
  const Outcome o = FilterWithCurl({false, PointM(0, 0, 0.1)});
  EXPECT_EQ(o.result.outcome, FilterOutcome::kSlid);
  EXPECT_FALSE(o.result.rotation_passed);
  for (std::size_t i = 1; i < o.asked.size(); ++i) EXPECT_EQ(o.asked[i], Attitude::kHeld) << i;
}

}  // namespace
