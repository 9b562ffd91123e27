// The SVG pictures: produced, well-formed XML with an svg root, and holding
// the expected elements (tools/sim/pictures.hpp).
#include "tools/sim/pictures.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "sim_test_support.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/sim/svg.hpp"

namespace {

// A deliberately small XML checker: tags balance, the root is <svg>,
// attributes are name="value" with no '<' inside, entities are the five
// predefined ones (or numeric), nothing but whitespace after the root.
// Returns "" when well-formed, else what is wrong; counts elements by name.
std::string CheckXml(const std::string& s, std::map<std::string, int>& counts) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  bool root_seen = false, root_closed = false;
  const auto is_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':';
  };
  const auto check_entities = [](const std::string& text) -> std::string {
    for (std::size_t k = 0; k < text.size(); ++k) {
      if (text[k] != '&') continue;
      const std::size_t end = text.find(';', k);
      if (end == std::string::npos) return "unterminated entity";
      const std::string e = text.substr(k + 1, end - k - 1);
      if (e != "amp" && e != "lt" && e != "gt" && e != "quot" && e != "apos" && !(e.size() > 1 && e[0] == '#')) {
        return "unknown entity &" + e + ";";
      }
    }
    return "";
  };
  while (i < s.size()) {
    if (s[i] != '<') {
      const std::size_t next = s.find('<', i);
      const std::string text = s.substr(i, next == std::string::npos ? std::string::npos : next - i);
      if (root_closed && text.find_first_not_of(" \n\r\t") != std::string::npos) return "text after the root";
      if (!root_seen && text.find_first_not_of(" \n\r\t") != std::string::npos) return "text before the root";
      if (const std::string e = check_entities(text); !e.empty()) return e;
      if (text.find('>') != std::string::npos) return "stray '>' in text";
      if (next == std::string::npos) break;
      i = next;
      continue;
    }
    if (s.compare(i, 5, "<?xml") == 0) {
      if (root_seen) return "xml declaration after the root";
      const std::size_t end = s.find("?>", i);
      if (end == std::string::npos) return "unterminated declaration";
      i = end + 2;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      const std::size_t end = s.find("-->", i);
      if (end == std::string::npos) return "unterminated comment";
      i = end + 3;
      continue;
    }
    const bool closing = i + 1 < s.size() && s[i + 1] == '/';
    std::size_t j = i + (closing ? 2 : 1);
    const std::size_t name_start = j;
    while (j < s.size() && is_name(s[j])) ++j;
    const std::string name = s.substr(name_start, j - name_start);
    if (name.empty()) return "empty tag name at " + std::to_string(i);
    if (closing) {
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size() || s[j] != '>') return "malformed closing tag </" + name;
      if (stack.empty() || stack.back() != name) return "unbalanced </" + name + ">";
      stack.pop_back();
      if (stack.empty()) root_closed = true;
      i = j + 1;
      continue;
    }
    if (root_closed) return "element after the root";
    if (!root_seen) {
      if (name != "svg") return "root is <" + name + ">, expected <svg>";
      root_seen = true;
    }
    // Attributes.
    bool self_closing = false;
    for (;;) {
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size()) return "unterminated tag <" + name;
      if (s[j] == '>') {
        ++j;
        break;
      }
      if (s[j] == '/' && j + 1 < s.size() && s[j + 1] == '>') {
        self_closing = true;
        j += 2;
        break;
      }
      const std::size_t a = j;
      while (j < s.size() && is_name(s[j])) ++j;
      if (j == a) return "bad attribute in <" + name + "> at " + std::to_string(j);
      if (j >= s.size() || s[j] != '=') return "attribute without value in <" + name + ">";
      ++j;
      if (j >= s.size() || (s[j] != '"' && s[j] != '\'')) return "unquoted attribute in <" + name + ">";
      const char q = s[j++];
      const std::size_t end = s.find(q, j);
      if (end == std::string::npos) return "unterminated attribute in <" + name + ">";
      const std::string value = s.substr(j, end - j);
      if (value.find('<') != std::string::npos) return "'<' in an attribute of <" + name + ">";
      if (const std::string e = check_entities(value); !e.empty()) return e;
      if (value.find("nan") != std::string::npos || value.find("inf") != std::string::npos) {
        if (s.compare(a, 4, "font") != 0) return "non-finite number in <" + name + ">";
      }
      j = end + 1;
    }
    ++counts[name];
    if (!self_closing) stack.push_back(name);
    i = j;
  }
  if (!root_seen) return "no root element";
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  return "";
}

TEST(XmlChecker, CatchesMalformedDocuments) {
  std::map<std::string, int> c;
  EXPECT_EQ(CheckXml("<svg><g><rect x=\"1\"/></g></svg>", c), "");
  EXPECT_EQ(c["rect"], 1);
  EXPECT_NE(CheckXml("<svg><g></svg>", c), "");
  EXPECT_NE(CheckXml("<html></html>", c), "");
  EXPECT_NE(CheckXml("<svg><rect x=1/></svg>", c), "");
  EXPECT_NE(CheckXml("<svg><text>a & b</text></svg>", c), "");
  EXPECT_NE(CheckXml("<svg></svg><svg></svg>", c), "");
  EXPECT_NE(CheckXml("<svg><circle r=\"nan\"/></svg>", c), "");
}

TEST(Svg, NumbersAndTextAreSafe) {
  EXPECT_EQ(tools::sim::svg::Num(12.5), "12.5");
  EXPECT_EQ(tools::sim::svg::Num(3.0), "3");
  EXPECT_EQ(tools::sim::svg::Num(-0.001), "0");
  EXPECT_THROW(tools::sim::svg::Num(std::numeric_limits<double>::quiet_NaN()), tools::ToolError);
  EXPECT_EQ(tools::sim::svg::Escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
  tools::sim::svg::Document doc(100, 100, "t <&>");
  doc.BeginGroup("");
  EXPECT_THROW((void)doc.Finish(), tools::ToolError);  // unbalanced group
  doc.EndGroup();
  std::map<std::string, int> c;
  EXPECT_EQ(CheckXml(doc.Finish(), c), "");
}

// The corner-like run: free motion, then down into the soil, then a pull
// along the floor, on the floor site with a building.
tools::sim::RunTrace DigTrace() {
  tools::sim::RunTrace t = sim_test::EmptyTrace();
  t.scenario_name = "picture <test> & co";
  t.phases = {{"free", 0, 0}, {"down", 0, 0}, {"pull", 0, 0}};
  sim_test::AddLine(t, {8, 1, 1.0}, {7, 0, 0.3}, 40, 0);
  sim_test::AddLine(t, {7, 0, 0.3}, {7, 0, -0.8}, 60, 1);
  sim_test::AddLine(t, {7, 0, -0.8}, {4, 0, -0.8}, 150, 2);
  return t;
}

std::filesystem::path TempDir(const std::string& tag) {
  return std::filesystem::temp_directory_path() / ("stickslip_pictures_" + tag + "_" + std::to_string(::getpid()));
}

TEST(Pictures, WritesThreeWellFormedSvgFilesWithTheirContent) {
  const tools::site::Site site = sim_test::FloorSite();
  const tools::sim::RunTrace trace = DigTrace();
  tools::sim::SoilModel soil(site);
  soil.CutAlong(trace);
  ASSERT_GT(soil.RemovedVolumeM3(), 1.0);

  const auto dir = TempDir("ok") / "nested";
  tools::sim::PictureOptions o;
  o.file_prefix = "corner_";
  const std::vector<std::string> files = tools::sim::WritePictures(trace, site, soil, dir.string(), o);
  ASSERT_EQ(files.size(), 3u);
  std::map<std::string, std::map<std::string, int>> counts;
  for (const std::string& f : files) {
    ASSERT_TRUE(std::filesystem::exists(f)) << f;
    EXPECT_EQ(std::filesystem::path(f).parent_path(), dir);
    EXPECT_TRUE(std::filesystem::path(f).filename().string().starts_with("corner_")) << f;
    const std::string text = tools::ReadTextFile(f);
    std::map<std::string, int>& c = counts[std::filesystem::path(f).filename().string()];
    EXPECT_EQ(CheckXml(text, c), "") << f;
    EXPECT_NE(text.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
    EXPECT_NE(text.find("picture &lt;test&gt; &amp; co"), std::string::npos) << "escaped title";
    EXPECT_NE(text.find("(m)"), std::string::npos) << "axes in metres";
    EXPECT_GE(c["title"], 1);
    EXPECT_GE(c["text"], 10);  // title, ticks, legend
  }
  const auto& side = counts["corner_side_view.svg"];
  EXPECT_GE(side.at("rect"), 20);       // stencil, building, target fills, legend
  EXPECT_GE(side.at("polyline"), 3);    // initial and final soil, teeth path
  EXPECT_GE(side.at("circle"), 6 * 3);  // sphere sections at 6 moments
  const auto& plan = counts["corner_plan_view.svg"];
  EXPECT_GE(plan.at("path"), 1);            // the stencil's footprint (the building is off the window)
  EXPECT_GE(plan.at("polyline"), 1);        // teeth path
  EXPECT_GE(plan.at("circle"), 9 + 5 * 5);  // the machine at moment 1, the bucket at 6 moments
  EXPECT_GE(plan.at("rect"), 20);           // cut depth map
  const auto& soil_svg = counts["corner_soil_profiles.svg"];
  EXPECT_GE(soil_svg.at("polyline"), 4);  // two profiles in two panels

  const std::string side_text = tools::ReadTextFile(files[0]);
  EXPECT_NE(side_text.find("stencil solid"), std::string::npos);
  EXPECT_NE(side_text.find("pull end"), std::string::npos) << "moment labels from the phases";
  std::filesystem::remove_all(TempDir("ok"));
}

TEST(Pictures, MomentsAreTheStartAndEndOfEachPhase) {
  const tools::sim::RunTrace trace = DigTrace();
  const auto m = tools::sim::PictureMoments(trace, 8);
  ASSERT_EQ(m.size(), 6u);
  EXPECT_EQ(m[0].sample, 0u);
  EXPECT_EQ(m[1].sample, 40u);
  EXPECT_EQ(m[2].sample, 41u);
  EXPECT_EQ(m[5].sample, trace.samples.size() - 1);
  EXPECT_NE(m[2].label.find("down start"), std::string::npos) << m[2].label;
  const auto few = tools::sim::PictureMoments(trace, 3);
  ASSERT_EQ(few.size(), 3u);
  EXPECT_EQ(few.front().sample, 0u);
  EXPECT_EQ(few.back().sample, trace.samples.size() - 1);
}

TEST(Pictures, SectionIsTakenWhereTheTeethFirstEnterTheSoil) {
  const tools::site::Site site = sim_test::FloorSite();
  const tools::sim::RunTrace trace = DigTrace();
  const tools::sim::SoilModel soil(site);
  const std::size_t s = tools::sim::SectionSample(trace, soil, {});
  EXPECT_GT(trace.samples[s - 1].teeth_m.z, 0.0);
  EXPECT_LT(trace.samples[s].teeth_m.z, 0.0);
  tools::sim::PictureOptions o;
  o.section_sample = 5;
  EXPECT_EQ(tools::sim::SectionSample(trace, soil, o), 5u);
  o.section_sample = 100000;
  EXPECT_THROW(tools::sim::SectionSample(trace, soil, o), tools::ToolError);
}

TEST(Pictures, UncutSoilStillGivesPictures) {
  const tools::site::Site site = sim_test::FloorSite(false);
  tools::sim::RunTrace trace = sim_test::EmptyTrace();
  sim_test::AddLine(trace, {7, 0, 1}, {5, 0, 1}, 20, 0);
  tools::sim::SoilModel soil(site);
  soil.CutAlong(trace);
  std::map<std::string, int> c;
  const std::string text = tools::sim::SoilProfilesSvg(trace, site, soil);
  EXPECT_EQ(CheckXml(text, c), "");
  EXPECT_NE(text.find("no soil was cut"), std::string::npos);
  EXPECT_EQ(CheckXml(tools::sim::PlanViewSvg(trace, site, soil), c), "");
}

TEST(Pictures, SoilDugBeyondTheStencilIsDrawnInRed) {
  const tools::site::Site site = sim_test::FloorSite(false);
  tools::sim::RunTrace trace = sim_test::EmptyTrace();
  sim_test::AddLine(trace, {7, 0, -0.5}, {4, 0, -0.5}, 30, 0);
  tools::sim::SoilModel soil(site);
  soil.SweepEdge({7, 0, -1.3}, {0, 1, 0}, {4, 0, -1.3}, {0, 1, 0}, 1.0);  // 30 cm into the floor
  const std::string red = "fill=\"url(#beyond)\"";
  const auto count = [&](const std::string& text) {
    std::size_t n = 0;
    for (std::size_t at = text.find(red); at != std::string::npos; at = text.find(red, at + 1)) ++n;
    return n;
  };
  const std::string side = tools::sim::SideViewSvg(trace, site, soil);
  const std::string profiles = tools::sim::SoilProfilesSvg(trace, site, soil);
  EXPECT_GE(count(side), 5u);  // the legend's swatch, and the sampled rows
  EXPECT_GE(count(profiles), 5u);

  tools::sim::SoilModel clean(site);
  clean.SweepEdge({7, 0, -0.9}, {0, 1, 0}, {4, 0, -0.9}, {0, 1, 0}, 1.0);
  EXPECT_EQ(count(tools::sim::SideViewSvg(trace, site, clean)), 1u);  // legend only
}

TEST(Pictures, EmptyOrNonFiniteTracesGiveClearErrorsAndNoFiles) {
  const tools::site::Site site = sim_test::FloorSite();
  const tools::sim::SoilModel soil(site);
  const auto dir = TempDir("bad");
  tools::sim::RunTrace empty = sim_test::EmptyTrace();
  try {
    (void)tools::sim::WritePictures(empty, site, soil, dir.string());
    FAIL() << "expected a ToolError";
  } catch (const tools::ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("no samples"), std::string::npos) << e.what();
  }
  tools::sim::RunTrace nan = DigTrace();
  nan.samples[7].teeth_m.x = std::numeric_limits<double>::infinity();
  try {
    (void)tools::sim::WritePictures(nan, site, soil, dir.string());
    FAIL() << "expected a ToolError";
  } catch (const tools::ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("samples[7]"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir));
}

}  // namespace
