#include "tools/campaign/dig.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tools::campaign {
namespace {

sim::Scenario Reference() {
  sim::Scenario s;
  s.name = "ref";
  s.plant.lag_s = 0.05;
  s.plant.noise_deg = 0;
  s.error.seed = 7;
  for (double d : {1.5, 7.0, 7.5, 5.0}) s.phases.push_back({"p", d});
  return s;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, '\t');) out.push_back(f);
  return out;
}

TEST(CampaignRandomise, SameSeedSameDigOtherSeedOtherDig) {
  const Noise noise;
  const sim::Scenario a = Randomise(Reference(), 5, noise), b = Randomise(Reference(), 5, noise);
  const sim::Scenario c = Randomise(Reference(), 6, noise);
  EXPECT_EQ(a.plant.lag_s, b.plant.lag_s);
  EXPECT_EQ(a.plant.noise_seed, b.plant.noise_seed);
  EXPECT_EQ(a.phases[1].duration_s, b.phases[1].duration_s);
  EXPECT_NE(a.plant.lag_s, c.plant.lag_s);
  EXPECT_NE(a.phases[1].duration_s, c.phases[1].duration_s);
}

TEST(CampaignRandomise, DrawsStayWithinTheStatedSpread) {
  const Noise noise;
  const sim::Scenario ref = Reference();
  bool some_longer = false, some_shorter = false;
  for (std::uint64_t seed = 1; seed <= 500; ++seed) {
    const sim::Scenario s = Randomise(ref, seed, noise);
    ASSERT_GE(s.plant.lag_s, noise.lag_min_s);
    ASSERT_LE(s.plant.lag_s, noise.lag_max_s);
    ASSERT_GE(s.plant.noise_deg, 0);
    ASSERT_LE(s.plant.noise_deg, noise.noise_deg_max);
    ASSERT_NE(s.plant.noise_seed, 0u);
    // The operator error is the sweep's: ±30°, ±50 %, seeded by the dig's seed.
    ASSERT_EQ(s.error.direction_deg, 30);
    ASSERT_EQ(s.error.magnitude, 0.5);
    ASSERT_EQ(s.error.seed, seed);
    for (std::size_t i = 0; i < ref.phases.size(); ++i) {
      const double f = s.phases[i].duration_s / ref.phases[i].duration_s;
      ASSERT_GE(f, 1 - noise.duration_spread);
      ASSERT_LE(f, 1 + noise.duration_spread);
      some_longer |= f > 1.1;
      some_shorter |= f < 0.9;
    }
  }
  EXPECT_TRUE(some_longer);
  EXPECT_TRUE(some_shorter);
}

TEST(CampaignRandomise, TheWrittenScenarioReplaysTheSameDig) {
  const std::string reference = std::string(STICKSLIP_REFERENCE_DIR) + "/scenarios/paper-corner.json";
  const sim::Scenario noisy = Randomise(sim::LoadScenario(reference), 93, Noise{});
  const std::string path = (std::filesystem::temp_directory_path() / "campaign_dig_test_noisy.json").string();
  std::ofstream(path) << NoisyScenarioJson(reference, noisy);
  const sim::Scenario back = sim::LoadScenario(path);
  std::filesystem::remove(path);
  EXPECT_EQ(sim::CompileRunScript(back, 0x1234, 0).bytes, sim::CompileRunScript(noisy, 0x1234, 0).bytes);
  EXPECT_NE(sim::CompileRunScript(back, 0x1234, 0).bytes,
            sim::CompileRunScript(sim::LoadScenario(reference), 0x1234, 0).bytes);
}

TEST(CampaignVerdicts, StencilIncursionAndStall) {
  DigResult r;
  r.tables_valid = true;
  r.k_m = 0.1;
  r.sticky_min_true_m = 0.1;
  r.beyond_tolerance_m3 = 0.001;
  r.min_target_fraction = 0.35;
  r.target_fraction = 0.5;
  EXPECT_FALSE(r.StencilViolated());
  EXPECT_FALSE(r.IncursionBelowK());
  EXPECT_FALSE(Stalled(r));
  r.sticky_min_true_m = 0.0999;
  EXPECT_TRUE(r.IncursionBelowK());
  r.beyond_stencil_m3 = 0.002;
  EXPECT_TRUE(r.StencilViolated());
  r.beyond_stencil_m3 = 0;
  r.teeth_penetration_m = 1e-4;
  EXPECT_TRUE(r.StencilViolated());
  r.target_fraction = 0.3;
  EXPECT_TRUE(Stalled(r));
  r.target_fraction = 0.5;
  r.longest_stop_s = kStallStop_s;
  EXPECT_TRUE(Stalled(r));
  // Refused tables are never counted as a clean dig.
  DigResult refused;
  EXPECT_TRUE(refused.StencilViolated());
  EXPECT_TRUE(refused.IncursionBelowK());
}

TEST(CampaignTsv, OneFieldPerColumnEndingInTheCompletionMark) {
  DigResult r;
  r.stencil = "corner";
  r.seed = 42;
  const auto header = Split(TsvHeader()), line = Split(TsvLine(r));
  ASSERT_EQ(header.size(), line.size());
  EXPECT_EQ(line.front(), "corner");
  EXPECT_EQ(line[1], "42");
  EXPECT_EQ(header.back(), "end");
  EXPECT_EQ(line.back(), "ok");
}

}  // namespace
}  // namespace tools::campaign
