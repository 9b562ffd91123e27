// stickslip-sim as a user meets it: exit codes and messages for bad input,
// the safe state for refused tables, and the files a good run writes.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <utility>
#include <sstream>
#include <string>

#include "test_tables.hpp"
#include "tools/common/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code;
  std::string output;  // stdout and stderr
};

Outcome Sim(const std::string& args) {
  const std::string cmd = std::string(STICKSLIP_SIM_BIN) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (p != nullptr && fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int status = p != nullptr ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

class SimCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("stickslip_sim_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const auto t =
        test_support::MakeTables(test_support::TestContents({}, test_support::CornerStencil(8.0, -1.8, 4.0)));
    const auto bytes = t.Bytes();
    tools::WriteFileAtomically((dir_ / "good.img").string(), bytes.data(), bytes.size());
    tools::WriteFileAtomically((dir_ / "truncated.img").string(), bytes.data(), bytes.size() / 2);
    Write("short.json", R"({"name": "short", "phases": [{"name": "p", "duration_s": 0.2, "reach": 0.5}]})");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string Path(const std::string& name) { return (dir_ / name).string(); }
  static void Write(const std::string& name, const std::string& text) { tools::WriteFileAtomically(Path(name), text); }
  static std::string Id() {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%x", test_support::kTestMachineId);
    return buf;
  }
  static std::string RunArgs(const std::string& tables, const std::string& scenario) {
    return "run --tables " + Path(tables) + " --scenario " + Path(scenario) + " --machine-id " + Id();
  }

  static fs::path dir_;
};

fs::path SimCli::dir_;

TEST_F(SimCli, HelpAndUnknownCommandOrOption) {
  EXPECT_EQ(Sim("--help").exit_code, 0);
  const Outcome unknown = Sim("frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("unknown command"), std::string::npos) << unknown.output;
  const Outcome option = Sim(RunArgs("good.img", "short.json") + " --bogus 3");
  EXPECT_EQ(option.exit_code, 2);
  EXPECT_NE(option.output.find("--bogus: unknown option"), std::string::npos) << option.output;
}

TEST_F(SimCli, MalformedScenarioNamesLineAndColumn) {
  Write("syntax.json", "{\n  \"name\": \"x\",\n  \"phases\": [ oops ]\n}\n");
  const Outcome o = Sim(RunArgs("good.img", "syntax.json"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("syntax.json: line 3, column"), std::string::npos) << o.output;
}

TEST_F(SimCli, UnknownKeyAndWrongTypeNameTheKey) {
  Write("key.json", R"({"name": "x", "phasez": []})");
  Outcome o = Sim(RunArgs("good.img", "key.json"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("phasez: unknown key"), std::string::npos) << o.output;
  Write("type.json", R"({"name": "x", "phases": [{"name": "p", "duration_s": "long"}]})");
  o = Sim(RunArgs("good.img", "type.json"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("phases[0].duration_s: expected a number"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("found string \"long\""), std::string::npos) << o.output;
  Write("range.json", R"({"name": "x", "phases": [{"name": "p", "duration_s": 1, "lift": 3}]})");
  o = Sim(RunArgs("good.img", "range.json"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("phases[0].lift: out of range"), std::string::npos) << o.output;
}

TEST_F(SimCli, MissingFilesAreNamed) {
  const Outcome o = Sim(RunArgs("nope.img", "short.json"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("nope.img: cannot open"), std::string::npos) << o.output;
}

TEST_F(SimCli, RefusedTablesKeepTheMachineInTheSafeState) {
  const fs::path out = dir_ / "truncated_run";
  Outcome o = Sim(RunArgs("truncated.img", "short.json") + " --out " + out.string());
  EXPECT_EQ(o.exit_code, 3);
  EXPECT_NE(o.output.find("tables refused: truncated"), std::string::npos) << o.output;
  // Every logged cycle is in the safe state.
  std::ifstream csv(out / "log.csv");
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_NE(line.find("safe_state,tables_invalid"), std::string::npos) << line;
  }
  EXPECT_EQ(rows, 20);

  o = Sim("run --tables " + Path("good.img") + " --scenario " + Path("short.json") + " --machine-id 1234abcd");
  EXPECT_EQ(o.exit_code, 3);
  EXPECT_NE(o.output.find("machine identity mismatch"), std::string::npos) << o.output;
}

TEST_F(SimCli, GoodRunWritesLogAndSummary) {
  const fs::path out = dir_ / "good_run";
  const Outcome o = Sim(RunArgs("good.img", "short.json") + " --out " + out.string() + " --tlm " + Path("run.tlm"));
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("20 cycles"), std::string::npos) << o.output;
  std::ifstream csv(out / "log.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("cycle,time_s,phase,measured_swing_deg", 0), 0u) << header;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  std::ifstream tlm(Path("run.tlm"));
  std::string first;
  std::getline(tlm, first);
  EXPECT_EQ(first.rfind("TLM ", 0), 0u);
  // No temporary files are left behind.
  for (const auto& e : fs::directory_iterator(out)) EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos);
}

TEST_F(SimCli, CompileWritesARunScript) {
  const Outcome o =
      Sim("compile --scenario " + Path("short.json") + " --machine-id " + Id() + " -o " + Path("run.bin"));
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(fs::file_size(Path("run.bin")), 96u + 20u * 9u);
}

TEST_F(SimCli, SlideRuleIsCheckedAndReachesTheRunScript) {
  Write("slide.json", R"({"name": "s", "slide": "sideways", "phases": [{"name": "p", "duration_s": 0.2}]})");
  Outcome o = Sim(RunArgs("good.img", "slide.json"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("slide: expected \"paper\""), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("found \"sideways\""), std::string::npos) << o.output;
  o = Sim(RunArgs("good.img", "short.json") + " --slide diagonal");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("--slide: expected \"paper\""), std::string::npos) << o.output;
  // Byte 56 of the header: 0 the controller's default, 1 paper, 2 tangent.
  for (const auto& [flag, code] :
       {std::pair<std::string, int>{"", 0}, {" --slide paper", 1}, {" --slide tangent", 2}}) {
    o = Sim("compile --scenario " + Path("short.json") + " --machine-id " + Id() + " -o " + Path("slide.bin") + flag);
    ASSERT_EQ(o.exit_code, 0) << o.output;
    std::ifstream bin(Path("slide.bin"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(bin)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 56u);
    EXPECT_EQ(static_cast<int>(static_cast<unsigned char>(bytes[56])), code) << flag;
  }
}

TEST_F(SimCli, TheLinkSourceReachesByte76AndALiveScriptNeedsALiveRun) {
  auto byte76 = [](const std::string& file) {
    std::ifstream bin(Path(file), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(bin)), std::istreambuf_iterator<char>());
    return bytes.size() > 76 ? static_cast<int>(static_cast<unsigned char>(bytes[76])) : -1;
  };
  Write("live.json", R"({"name": "l", "link": {"source": "live"}, "phases": [{"name": "p", "duration_s": 0.2}]})");
  Outcome o = Sim("compile --scenario " + Path("live.json") + " --machine-id " + Id() + " -o " + Path("live.bin"));
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("(operator: live frames)"), std::string::npos) << o.output;
  EXPECT_EQ(byte76("live.bin"), 1);
  // --live makes any scenario live, and --duration-s sets its length.
  o = Sim("compile --scenario " + Path("short.json") + " --machine-id " + Id() + " -o " + Path("short_live.bin") +
          " --live --duration-s 0.5");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(byte76("short_live.bin"), 1);
  EXPECT_EQ(fs::file_size(Path("short_live.bin")), 96u + 50u * 9u);
  o = Sim("compile --scenario " + Path("short.json") + " --machine-id " + Id() + " -o " + Path("short.bin"));
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(byte76("short.bin"), 0);
  // Without a transport a live script has no operator: the run says so.
  o = Sim(RunArgs("good.img", "live.json"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("operator source (byte 76) is 1, live frames, but this run has no operator transport"),
            std::string::npos)
      << o.output;
  Write("bad_source.json",
        R"({"name": "b", "link": {"source": "radio"}, "phases": [{"name": "p", "duration_s": 0.2}]})");
  o = Sim(RunArgs("good.img", "bad_source.json"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("expected \"script\" (the phases' operator) or \"live\""), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("found \"radio\""), std::string::npos) << o.output;
}

TEST_F(SimCli, MinimumTargetRemovedIsRangeChecked) {
  Write("min.json", R"({"name": "m", "min_target_removed": 1.5, "phases": [{"name": "p", "duration_s": 0.2}]})");
  const Outcome o = Sim(RunArgs("good.img", "min.json"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("min_target_removed: out of range"), std::string::npos) << o.output;
}

TEST_F(SimCli, PhaseNamesWithCommasAreQuotedInTheLog) {
  Write("comma.json", R"({"name": "c", "phases": [{"name": "in, then \"down\"", "duration_s": 0.05, "reach": -0.5}]})");
  const fs::path out = dir_ / "comma_run";
  const Outcome o = Sim(RunArgs("good.img", "comma.json") + " --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  std::ifstream csv(out / "log.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_NE(row.find(",\"in, then \"\"down\"\"\","), std::string::npos) << row;
  // The quoted field keeps the column count of the header.
  auto columns = [](const std::string& line) {
    int n = 1;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) ++n;
    }
    return n;
  };
  EXPECT_EQ(columns(row), columns(header));
}

}  // namespace
