// The run script's header (hal/common/run_script): what it accepts, what it
// refuses, and how its choices reach the controller's configuration, the
// same on the host and on the boards.
#include <gtest/gtest.h>

#include <vector>

#include "core/tables/image_format.hpp"
#include "hal/common/run_script.hpp"

namespace {

std::vector<std::uint8_t> Script(std::uint8_t slide_rule, std::int32_t k_um) {
  std::vector<std::uint8_t> s(hal::kRunScriptHeaderBytes + 2 * hal::kRunScriptCommandBytes, 0);
  core::image::WriteU32(&s[0], hal::kRunScriptMagic);
  core::image::WriteU16(&s[4], hal::kRunScriptVersion);
  core::image::WriteU32(&s[8], 2);       // cycles
  core::image::WriteU32(&s[12], 10000);  // period, µs
  core::image::WriteI32(&s[48], k_um);
  s[56] = slide_rule;
  return s;
}

TEST(RunScript, CarriesTheSlideRuleToTheConfiguration) {
  struct Case {
    std::uint8_t byte;
    core::SlideRule expected;
  };
  for (const Case c : {Case{0, core::SlideRule::kMaskThenTangent},  // the controller's default stays
                       Case{1, core::SlideRule::kPaperMask}, Case{2, core::SlideRule::kMaskThenTangent}}) {
    const std::vector<std::uint8_t> bytes = Script(c.byte, 0);
    hal::RunScript script;
    const char* error = nullptr;
    ASSERT_TRUE(script.Load(bytes.data(), bytes.size(), error)) << error;
    core::ControllerConfig config = core::DefaultControllerConfig();
    hal::ApplyRunSettings(script.settings(), config);
    EXPECT_EQ(config.slide, c.expected) << int{c.byte};
    EXPECT_EQ(config.period_us, 10000u);
  }
}

TEST(RunScript, RefusesAnUnknownSlideRule) {
  const std::vector<std::uint8_t> bytes = Script(3, 0);
  hal::RunScript script;
  const char* error = nullptr;
  EXPECT_FALSE(script.Load(bytes.data(), bytes.size(), error));
  ASSERT_NE(error, nullptr);
  EXPECT_STREQ(error, "run script settings out of range");
}

TEST(RunScript, AScriptKBelowTheStepBoundTightensTheStep) {
  const std::vector<std::uint8_t> bytes = Script(0, 40000);  // 4 cm, below the 5 cm default step
  hal::RunScript script;
  const char* error = nullptr;
  ASSERT_TRUE(script.Load(bytes.data(), bytes.size(), error)) << error;
  core::ControllerConfig config = core::DefaultControllerConfig();
  config.k_um = core::kKNotRequested;  // as the firmware loop asks
  hal::ApplyRunSettings(script.settings(), config);
  EXPECT_EQ(config.k_um, 40000);  // the script's request
  EXPECT_EQ(core::ApplyClearanceK(config, config.k_um, 150000), core::KSource::kRequested);
  EXPECT_EQ(config.k_um, 40000);
  EXPECT_LE(config.max_sphere_step_um, config.k_um);  // no tunnelling: the step never exceeds k
}

TEST(RunScript, AScriptKOfZeroRequestsNothing) {
  const std::vector<std::uint8_t> bytes = Script(0, 0);
  hal::RunScript script;
  const char* error = nullptr;
  ASSERT_TRUE(script.Load(bytes.data(), bytes.size(), error)) << error;
  core::ControllerConfig config = core::DefaultControllerConfig();
  config.k_um = core::kKNotRequested;
  hal::ApplyRunSettings(script.settings(), config);
  EXPECT_EQ(config.k_um, core::kKNotRequested);
  EXPECT_EQ(core::ApplyClearanceK(config, config.k_um, 150000), core::KSource::kImageSuggestion);
  EXPECT_EQ(config.k_um, 150000);
}

}  // namespace
