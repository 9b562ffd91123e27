// The run script's header (hal/common/run_script): what it accepts, what it
// refuses, and how its choices reach the controller's configuration, the
// same on the host and on the boards.
#include <gtest/gtest.h>

#include <string>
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
  core::image::WriteU32(&s[64], 0x53544E31u);  // the operator station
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
    ASSERT_EQ(script.Load(bytes.data(), bytes.size()), core::Status::kOk) << script.error();
    core::ControllerConfig config = core::DefaultControllerConfig();
    hal::ApplyRunSettings(script.settings(), config);
    EXPECT_EQ(config.slide, c.expected) << int{c.byte};
    EXPECT_EQ(config.period_us, 10000u);
  }
}

TEST(RunScript, RefusesAnUnknownSlideRule) {
  const std::vector<std::uint8_t> bytes = Script(3, 0);
  hal::RunScript script;
  EXPECT_EQ(script.Load(bytes.data(), bytes.size()), core::Status::kOutOfRange);
  EXPECT_NE(std::string(script.error()).find("slide rule (byte 56) out of range"), std::string::npos) << script.error();
}

// Loads `bytes`; "" when accepted, else the reason.
std::string LoadError(const std::vector<std::uint8_t>& bytes) {
  hal::RunScript script;
  if (script.Load(bytes.data(), bytes.size()) == core::Status::kOk) return "";
  return script.error()[0] != '\0' ? script.error() : "(no reason)";
}

TEST(RunScript, EveryHeaderFieldIsBounded) {
  struct Case {
    std::size_t at;
    std::int64_t value;
    int width;
    const char* reason;  // "" : accepted
  };
  const Case cases[] = {
      {6, 1, 2, "bytes 6..7 (reserved) are not 0"},
      {8, 0, 4, "cycle count (byte 8) out of range"},
      {8, 10000001, 4, "cycle count (byte 8) out of range"},
      {12, 0, 4, "period (byte 12) out of range"},
      {12, 19, 4, "period (byte 12) out of range"},
      {12, 20, 4, ""},
      {12, 100000, 4, ""},
      {12, 1000000, 4, "link timeout (byte 68) shorter than two periods"},  // with the default 200 ms
      {12, 1000001, 4, "period (byte 12) out of range"},
      {12, 14000000, 4, "period (byte 12) out of range"},  // overflowed int64 in the controller's Increment
      {32, 10000000, 4, ""},
      {32, 10000001, 4, "plant lag (byte 32) out of range"},
      {36, 1, 4, ""},
      {36, 1 << 24, 4, ""},
      {36, -1, 4, "encoder LSB (byte 36) out of range"},
      {36, 3, 4, "encoder LSB (byte 36) out of range"},
      {36, 1 << 25, 4, "encoder LSB (byte 36) out of range"},
      {40, 59652324, 4, ""},
      {40, -1, 4, "sensor noise (byte 40) out of range"},
      {40, 59652325, 4, "sensor noise (byte 40) out of range"},
      {48, 1000, 4, ""},
      {48, 5000000, 4, ""},
      {48, -1, 4, "k (byte 48) out of range"},
      {48, 999, 4, "k (byte 48) out of range"},
      {48, 5000001, 4, "k (byte 48) out of range"},
      {56, 3, 1, "slide rule (byte 56) out of range"},
      {64, 0, 4, "operator station ID (byte 64) is 0"},
      {68, 19999, 4, "link timeout (byte 68) out of range"},
      {68, 20000, 4, ""},
      {68, 5000000, 4, ""},
      {68, 5000001, 4, "link timeout (byte 68) out of range"},
      {72, 999, 4, "link delay (byte 72) out of range"},
      {72, 1000, 4, ""},
      {72, 200000, 4, ""},  // the default timeout
      {72, 200001, 4, "link delay (byte 72) out of range"},
      {76, 1, 1, ""},  // live frames
      {76, 2, 1, "operator source (byte 76) out of range: expected 0 (the script's operator) or 1 (live frames)"},
      {76, 0x200, 4, "filter flags (byte 77) use bits 1..7"},
      {76, 0x01000001, 4, "bytes 78..79 (reserved) are not 0"},
      {80, 2000000, 4, ""},
      {80, 2000001, 4, "approach band (byte 80) out of range"},
      {80, -1, 4, "approach band (byte 80) out of range"},
      {84, 1, 4, ""},           // self-collision pair (0, 1)
      {84, 0x0FFFFFFF, 4, ""},  // all 28 pairs (the image's links are checked at start)
      {84, 0x10000000, 4, "self-collision pairs (byte 84) use bits 28..31"},
      {84, static_cast<std::int64_t>(0x80000000u), 4, "self-collision pairs (byte 84) use bits 28..31"},
      {88, 2000000, 4, ""},
      {88, 2000001, 4, "warning band (byte 88) out of range"},
      {88, -1, 4, "warning band (byte 88) out of range"},  // u32 0xFFFFFFFF
      {92, 100000001, 4, "cycle work budget (byte 92) out of range"},
  };
  for (const Case& c : cases) {
    std::vector<std::uint8_t> bytes = Script(0, 0);
    if (c.width == 1) bytes[c.at] = static_cast<std::uint8_t>(c.value);
    if (c.width == 2) core::image::WriteU16(&bytes[c.at], static_cast<std::uint16_t>(c.value));
    if (c.width == 4) core::image::WriteU32(&bytes[c.at], static_cast<std::uint32_t>(c.value));
    const std::string error = LoadError(bytes);
    if (std::string(c.reason).empty()) {
      EXPECT_EQ(error, "") << "byte " << c.at << " = " << c.value;
    } else {
      EXPECT_NE(error.find(c.reason), std::string::npos) << "byte " << c.at << " = " << c.value << ": " << error;
    }
  }
}

TEST(RunScript, EveryCommandIsBounded) {
  struct Case {
    std::size_t at;  // in the script
    std::int16_t value;
    const char* reason;
  };
  // Cycle 0's command starts at byte 96, cycle 1's at 105.
  const Case cases[] = {
      {96, 1000, ""},
      {102, -1000, ""},
      {105, 1001, "command of cycle 1 (byte 105): reach 1001 outside -1000 .. 1000"},
      {102, -1001, "command of cycle 0 (byte 102): curl -1001 outside -1000 .. 1000"},
      {109, INT16_MIN, "command of cycle 1 (byte 109): lift -32768 outside"},
  };
  for (const Case& c : cases) {
    std::vector<std::uint8_t> bytes = Script(0, 0);
    core::image::WriteU16(&bytes[c.at], static_cast<std::uint16_t>(c.value));
    const std::string error = LoadError(bytes);
    if (std::string(c.reason).empty()) {
      EXPECT_EQ(error, "") << c.at;
    } else {
      EXPECT_NE(error.find(c.reason), std::string::npos) << c.at << ": " << error;
    }
  }
  for (const std::uint8_t flags : {std::uint8_t{0x20}, std::uint8_t{0x80}}) {
    std::vector<std::uint8_t> bytes = Script(0, 0);
    bytes[113] = flags;  // cycle 1's flags
    EXPECT_NE(LoadError(bytes).find("command of cycle 1 (byte 113): flags use bits 5-7"), std::string::npos)
        << int{flags};
  }
  std::vector<std::uint8_t> bytes = Script(0, 0);
  bytes[113] = 3 | 7 << 2;  // acknowledge, link lost and the last link fault: all known
  EXPECT_EQ(LoadError(bytes), "");
}

TEST(RunScript, TheLinkSettingsReachTheLinkAndTheFlagsEachCycle) {
  std::vector<std::uint8_t> bytes = Script(0, 0);
  core::image::WriteU32(&bytes[68], 300000);
  core::image::WriteU32(&bytes[72], 30000);
  bytes[hal::kRunScriptHeaderBytes + 8] = 1 | static_cast<std::uint8_t>(hal::ScriptLinkFault::kMisaddress) << 2;
  bytes[hal::kRunScriptHeaderBytes + hal::kRunScriptCommandBytes + 8] = 2;
  hal::RunScript script;
  ASSERT_EQ(script.Load(bytes.data(), bytes.size()), core::Status::kOk) << script.error();
  core::link::LinkConfig link{};
  hal::ApplyRunLinkSettings(script.settings(), link);
  EXPECT_EQ(link.source_id, 0x53544E31u);
  EXPECT_EQ(link.timeout_us, 300000u);
  EXPECT_EQ(link.max_delay_us, 30000u);
  hal::ScriptedCommand c{};
  ASSERT_TRUE(script.CommandAt(0, c));
  EXPECT_TRUE(c.command.acknowledge);
  EXPECT_FALSE(c.link_lost);
  EXPECT_EQ(c.link_fault, hal::ScriptLinkFault::kMisaddress);
  ASSERT_TRUE(script.CommandAt(1, c));
  EXPECT_TRUE(c.link_lost);
  EXPECT_EQ(c.link_fault, hal::ScriptLinkFault::kNone);
  EXPECT_FALSE(script.CommandAt(2, c));
  // Zeros keep the link's defaults.
  const std::vector<std::uint8_t> plain = Script(0, 0);
  ASSERT_EQ(script.Load(plain.data(), plain.size()), core::Status::kOk);
  core::link::LinkConfig defaults{};
  hal::ApplyRunLinkSettings(script.settings(), defaults);
  EXPECT_EQ(defaults.timeout_us, core::link::kDefaultTimeoutUs);
  EXPECT_EQ(defaults.max_delay_us, core::link::kDefaultMaxDelayUs);
}

TEST(RunScript, ByteSeventySixChoosesTheOperatorSource) {
  std::vector<std::uint8_t> bytes = Script(0, 0);
  hal::RunScript script;
  ASSERT_EQ(script.Load(bytes.data(), bytes.size()), core::Status::kOk) << script.error();
  EXPECT_EQ(script.settings().link.source, hal::RunOperatorSource::kScript);
  bytes[76] = 1;
  ASSERT_EQ(script.Load(bytes.data(), bytes.size()), core::Status::kOk) << script.error();
  EXPECT_EQ(script.settings().link.source, hal::RunOperatorSource::kLive);
  // The rest of the run is the script's all the same.
  EXPECT_EQ(script.settings().cycle_count, 2u);
  EXPECT_EQ(script.settings().link.station_id, 0x53544E31u);
}

TEST(RunScript, ATimeoutShorterThanTwoPeriodsIsRefused) {
  std::vector<std::uint8_t> bytes = Script(0, 0);
  core::image::WriteU32(&bytes[12], 20000);  // 20 ms period
  core::image::WriteU32(&bytes[68], 39999);
  EXPECT_NE(LoadError(bytes).find("shorter than two periods"), std::string::npos);
  core::image::WriteU32(&bytes[68], 40000);
  EXPECT_EQ(LoadError(bytes), "");
}

TEST(RunScript, AScriptKBelowTheStepBoundTightensTheStep) {
  const std::vector<std::uint8_t> bytes = Script(0, 40000);  // 4 cm, below the 5 cm default step
  hal::RunScript script;
  ASSERT_EQ(script.Load(bytes.data(), bytes.size()), core::Status::kOk) << script.error();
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
  ASSERT_EQ(script.Load(bytes.data(), bytes.size()), core::Status::kOk) << script.error();
  core::ControllerConfig config = core::DefaultControllerConfig();
  config.k_um = core::kKNotRequested;
  hal::ApplyRunSettings(script.settings(), config);
  EXPECT_EQ(config.k_um, core::kKNotRequested);
  EXPECT_EQ(core::ApplyClearanceK(config, config.k_um, 150000), core::KSource::kImageSuggestion);
  EXPECT_EQ(config.k_um, 150000);
}

// Each refusal is a status of its kind, with a reason; an accepted script
// after a refused one has none.
TEST(RunScript, RefusalsCarryAStatusAndAReason) {
  struct Case {
    std::size_t size;  // 0: the whole script
    std::size_t at;
    std::uint8_t byte;
    core::Status status;
  };
  const Case cases[] = {
      {hal::kRunScriptHeaderBytes - 1, 0, 0x53, core::Status::kDataLoss},    // shorter than the header
      {hal::kRunScriptHeaderBytes + 1, 0, 0x53, core::Status::kDataLoss},    // fewer commands
      {0, 0, 0x00, core::Status::kInvalidArgument},                          // magic
      {0, 4, 0x01, core::Status::kUnimplemented},                            // the old version
      {0, 4, 0x02, core::Status::kUnimplemented},                            // the operator link's first
      {0, 4, 0x04, core::Status::kUnimplemented},                            // a newer one
      {0, 56, 0x03, core::Status::kOutOfRange},                              // slide rule
      {0, hal::kRunScriptHeaderBytes + 8, 0x20, core::Status::kOutOfRange},  // a command's flags
  };
  for (const Case& c : cases) {
    std::vector<std::uint8_t> bytes = Script(0, 0);
    bytes[c.at] = c.byte;
    hal::RunScript script;
    EXPECT_EQ(script.Load(bytes.data(), c.size == 0 ? bytes.size() : c.size), c.status) << "byte " << c.at;
    EXPECT_STRNE(script.error(), "") << "byte " << c.at;
    const std::vector<std::uint8_t> good = Script(0, 0);
    EXPECT_EQ(script.Load(good.data(), good.size()), core::Status::kOk);
    EXPECT_STREQ(script.error(), "");
  }
}

}  // namespace

TEST(RunScript, CarriesTheWarningBandToTheConfiguration) {
  std::vector<std::uint8_t> bytes = Script(0, 0);
  core::image::WriteU32(&bytes[88], 200000);  // 20 cm
  hal::RunScript script;
  ASSERT_EQ(script.Load(bytes.data(), bytes.size()), core::Status::kOk) << script.error();
  EXPECT_EQ(script.settings().warning_band_um, 200000);
  core::ControllerConfig config = core::DefaultControllerConfig();
  EXPECT_EQ(config.warning_band_um, 0);  // no warning zone unless a run asks
  hal::ApplyRunSettings(script.settings(), config);
  EXPECT_EQ(config.warning_band_um, 200000);
  EXPECT_EQ(core::ValidateControllerConfig(config), core::ConfigFault::kNone);
  config.warning_band_um = core::kMaxWarningBandUm + 1;
  EXPECT_EQ(core::ValidateControllerConfig(config), core::ConfigFault::kWarningBandOutOfRange);
  config.warning_band_um = -1;
  EXPECT_EQ(core::ValidateControllerConfig(config), core::ConfigFault::kWarningBandOutOfRange);
}

TEST(RunScript, TheSelfCollisionPairsReachTheConfiguration) {
  std::vector<std::uint8_t> bytes = Script(0, 0);
  hal::RunScript script;
  ASSERT_EQ(script.Load(bytes.data(), bytes.size()), core::Status::kOk) << script.error();
  core::ControllerConfig config = core::DefaultControllerConfig();
  hal::ApplyRunSettings(script.settings(), config);
  EXPECT_EQ(config.self_collision_pairs, 0u) << "none: today's behaviour";
  const std::uint32_t pairs = (1u << 3) | (1u << 9);  // (0, 4) tracks-bucket and (1, 4) house-bucket
  core::image::WriteU32(&bytes[84], pairs);
  ASSERT_EQ(script.Load(bytes.data(), bytes.size()), core::Status::kOk) << script.error();
  hal::ApplyRunSettings(script.settings(), config);
  EXPECT_EQ(config.self_collision_pairs, pairs);
  EXPECT_EQ(core::ValidateControllerConfig(config), core::ConfigFault::kNone);
  config.self_collision_pairs = 1u << 27;  // (6, 7): fits kMaxLinks, not a five-link excavator
  EXPECT_EQ(core::ValidateControllerConfig(config), core::ConfigFault::kNone);
  config.self_collision_pairs = 1u << 28;
  EXPECT_EQ(core::ValidateControllerConfig(config), core::ConfigFault::kSelfPairsOutOfRange);
  EXPECT_NE(std::string(core::ConfigFaultName(core::ConfigFault::kSelfPairsOutOfRange)).find("self_collision"),
            std::string::npos);
}
