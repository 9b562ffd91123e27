// The station's pieces without a browser: the telemetry decoder against the
// core's encoder, the page's messages and what frames they make, the
// recordings' parsers on good and hostile input, and the static file paths.
#include <gtest/gtest.h>

#include <random>

#include "core/cycle/telemetry_codec.hpp"
#include "core/link/link_frame.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/station/operator_input.hpp"
#include "tools/site/site.hpp"
#include "tools/station/replay.hpp"
#include "tools/station/site_gltf.hpp"
#include "tools/station/telemetry_decode.hpp"
#include "tools/station/view_sample.hpp"
#include "tools/station/web_server.hpp"

namespace {

using namespace tools::station;

core::TelemetryRecord RandomRecord(std::mt19937& rng) {
  std::uniform_int_distribution<std::int32_t> any;
  core::TelemetryRecord r{};
  r.cycle = static_cast<std::uint32_t>(any(rng));
  r.time_us = static_cast<std::uint64_t>(static_cast<std::uint32_t>(any(rng))) << 20;
  for (auto& q : r.measured.q) q.raw = any(rng);
  for (auto& q : r.setpoint.q) q.raw = any(rng);
  r.command = {static_cast<std::int16_t>(any(rng) % 1001), -7, 1000, -1000, true};
  r.commanded_um = {any(rng), any(rng), any(rng)};
  r.filtered_um = {any(rng), any(rng), any(rng)};
  for (auto& c : r.link_clearance_um) c = any(rng);
  r.manipulator_clearance_um = any(rng);
  r.outcome = core::FilterOutcome::kSlidTangent;
  r.lambda = {true, false, true};
  r.status = core::CycleStatus::kSafeState;
  r.fault = core::FaultCode::kLinkTimeout;
  r.voxel_reads = 12345;
  r.contact_spheres = 3;
  r.clearance_passes = 2;
  r.link.state = core::link::LinkState::kDegraded;
  r.link.last_good_age_us = 0xFFFFFFFFu;
  r.link.last_sequence = 99;
  r.link.counters = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  r.approach_scale = static_cast<std::uint16_t>(any(rng) & 0x3FF);
  r.link_zones = static_cast<std::uint16_t>(any(rng));
  r.self_clearance_um = static_cast<std::int32_t>(rng());  // the tail fields round-trip too
  r.self_pair = static_cast<std::uint8_t>(rng());
  return r;
}

TEST(StationTelemetry, DecodesWhatTheCoreEncodesAndRefusesOtherSizes) {
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const core::TelemetryRecord r = RandomRecord(rng);
    std::uint8_t bytes[core::kTelemetryBytes];
    core::EncodeTelemetry(r, bytes);
    Telemetry t;
    ASSERT_TRUE(DecodeTelemetry(bytes, sizeof bytes, t));
    std::uint8_t again[core::kTelemetryBytes];
    t.record.outcome = static_cast<core::FilterOutcome>(t.outcome);
    t.record.status = static_cast<core::CycleStatus>(t.status);
    t.record.fault = static_cast<core::FaultCode>(t.fault);
    t.record.link.state = static_cast<core::link::LinkState>(t.link_state);
    core::EncodeTelemetry(t.record, again);
    ASSERT_EQ(0, std::memcmp(bytes, again, sizeof bytes)) << "record " << i;
    EXPECT_FALSE(DecodeTelemetry(bytes, sizeof bytes - 1, t));
    EXPECT_FALSE(DecodeTelemetry(nullptr, sizeof bytes, t));
  }
  EXPECT_EQ("slid_tangent", OutcomeName(static_cast<std::uint8_t>(core::FilterOutcome::kSlidTangent)));
  EXPECT_EQ("code 200", FaultName(200));
}

TEST(StationTelemetry, ReadsTlmLinesAndSaysWhatIsWrongWithBadOnes) {
  std::mt19937 rng(5);
  const core::TelemetryRecord r = RandomRecord(rng);
  std::uint8_t bytes[core::kTelemetryBytes];
  char hex[2 * core::kTelemetryBytes + 1];
  core::EncodeTelemetry(r, bytes);
  core::TelemetryToHex(bytes, hex);
  Telemetry t;
  EXPECT_EQ("", DecodeTelemetryLine(std::string("[uart] TLM ") + hex + "\r", t));
  EXPECT_EQ(r.cycle, t.record.cycle);
  EXPECT_NE("", DecodeTelemetryLine("TLM 00", t));
  std::string bad = std::string("TLM ") + hex;
  bad[10] = 'g';
  EXPECT_NE(DecodeTelemetryLine(bad, t).find("not a hex digit at character 11"), std::string::npos);
  EXPECT_NE("", DecodeTelemetryLine("no record here", t));
}

TEST(StationReplay, ATelemetryStreamCarriesTheIncursionLogAndTheZones) {
  core::TelemetryRecord r{};
  r.cycle = 7;
  r.link_zones = 2u << 8;  // link 4 stop
  std::uint8_t bytes[core::kTelemetryBytes];
  char hex[2 * core::kTelemetryBytes + 1];
  core::EncodeTelemetry(r, bytes);
  core::TelemetryToHex(bytes, hex);
  const std::string inc =
      "INC seq=0 link=4 zone=stop cycle=7 t_us=70000 dur_us=30000 cycles=3 min_um=99000 at=8 outcome=slid seen=8 "
      "open=0 lost=0";
  const std::string text = std::string("TLM ") + hex + "\nOUT zone=stop lamp=2\n" + inc + "\r\n";
  const Recording rec = ParseTlmLines(text, "run.tlm", 5);
  ASSERT_EQ(rec.samples.size(), 1u);
  EXPECT_EQ(rec.samples[0].zones[4], "stop");
  EXPECT_EQ(rec.samples[0].zones[0], "clear");
  ASSERT_EQ(rec.incursions.size(), 1u);
  EXPECT_EQ(rec.incursions[0].link, 4u);
  EXPECT_EQ(rec.incursions[0].min_clearance_um, 99000);
  const nlohmann::json log = ReplayIncursions(rec, {"tracks", "house", "boom", "stick", "bucket"});
  EXPECT_EQ(log["count"], 1);
  EXPECT_EQ(log["stop"], 1);
  EXPECT_EQ(log["list"][0]["name"], "bucket");
  EXPECT_EQ(log["list"][0]["i"], 0);  // the sample of cycle 7
  // Hostile lines are refused with the line and the field.
  for (
      const auto& [line, why] : std::vector<std::pair<std::string, std::string>>{
          {"INC seq=0", "expected the 13 fields"},
          {inc + " extra=1", "expected the 13 fields"},
          {"INC seq=0 link=9 zone=stop cycle=7 t_us=1 dur_us=1 cycles=1 min_um=1 at=1 outcome=slid seen=0 open=0 "
           "lost=0",
           "link: expected an integer 0 .. 7"},
          {"INC seq=0 link=1 zone=red cycle=7 t_us=1 dur_us=1 cycles=1 min_um=1 at=1 outcome=slid seen=0 open=0 lost=0",
           "zone: expected warning or stop"},
          {"INC seq=0 link=1 zone=stop cycle=7 t_us=1 dur_us=1 cycles=1 min_um=-2147483649 at=1 outcome=slid seen=0 "
           "open=0 lost=0",
           "min_um: expected an integer"},
          {"INC seq=0 seq=0 link=1 zone=stop cycle=7 t_us=1 dur_us=1 cycles=1 min_um=1 at=1 outcome=slid seen=0 open=0",
           "given twice"},
      }) {
    try {
      ParseTlmLines(std::string("TLM ") + hex + "\n" + line + "\n", "bad.tlm", 5);
      ADD_FAILURE() << "accepted: " << line;
    } catch (const tools::ToolError& e) {
      EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
}

TEST(StationInput, PageMessagesAreCheckedAndOnlyTheDeadManMoves) {
  OperatorInput in;
  bool stop = false;
  EXPECT_EQ("", ParsePageMessage(R"({"type":"input","deadman":true,"ack":false,"axes":[0.5,-1,0,1]})", in, stop));
  core::OperatorCommand c = CommandOf(in);
  EXPECT_EQ(500, c.reach);
  EXPECT_EQ(-1000, c.swing);
  EXPECT_EQ(1000, c.curl);
  in.deadman = false;
  c = CommandOf(in);
  EXPECT_EQ(0, c.reach);
  EXPECT_EQ(0, c.swing);
  // The acknowledgement goes at neutral, even with the dead-man held.
  in.deadman = true;
  in.acknowledge = true;
  c = CommandOf(in);
  EXPECT_TRUE(c.acknowledge);
  EXPECT_EQ(0, c.reach);
  const OperatorInput before = in;
  for (const char* bad : {"", "[]", "{\"type\":1}", R"({"type":"input","deadman":1,"ack":false,"axes":[0,0,0,0]})",
                          R"({"type":"input","deadman":true,"ack":false,"axes":[0,0,0]})",
                          R"({"type":"input","deadman":true,"ack":false,"axes":[0,0,0,1.5]})",
                          R"({"type":"input","deadman":true,"ack":false,"axes":[0,0,"x",0]})", R"({"type":"fly"})"}) {
    EXPECT_NE("", ParsePageMessage(bad, in, stop)) << bad;
    EXPECT_FALSE(stop);
    EXPECT_EQ(before.axes, in.axes) << bad;
  }
  EXPECT_NE(ParsePageMessage(std::string(5000, '['), in, stop).find("5000 bytes"), std::string::npos);
  EXPECT_EQ("stop", ParsePageMessage(R"({"type":"stop"})", in, stop));
  EXPECT_TRUE(stop);
}

TEST(StationInput, FramesOnlyWhileTheInputIsFreshAndFromTheDriver) {
  CommandSource source(0x53544E31u, 0x1234u);
  std::uint8_t frame[core::link::kCommandFrameBytes];
  EXPECT_FALSE(source.NextFrame(1'000'000, frame));  // no page yet
  OperatorInput in;
  in.deadman = true;
  in.axes = {0.25, 0, 0, 0};
  source.OnInput(in, 1'000'000, 7);
  ASSERT_TRUE(source.NextFrame(1'020'000, frame));
  core::link::CommandFrame decoded{};
  ASSERT_EQ(core::link::FrameVerdict::kOk, core::link::DecodeCommandFrame(frame, sizeof frame, decoded));
  EXPECT_EQ(250, decoded.command.reach);
  EXPECT_EQ(1u, decoded.sequence);
  EXPECT_EQ(0x1234u, decoded.destination_id);
  EXPECT_EQ(0x53544E31u, decoded.source_id);
  ASSERT_TRUE(source.NextFrame(1'000'000 + kInputFreshUs, frame));
  EXPECT_FALSE(source.NextFrame(1'000'001 + kInputFreshUs, frame));  // the page went quiet
  source.OnInput(in, 2'000'000, 7);
  source.Stop(8);  // another page's stop changes nothing
  EXPECT_TRUE(source.NextFrame(2'000'000, frame));
  source.Stop(7);
  EXPECT_FALSE(source.NextFrame(2'000'000, frame));
  EXPECT_EQ(3u, source.frames_sent());
}

constexpr const char* kHeader =
    "cycle,time_s,phase,measured_swing_deg,measured_boom_deg,measured_stick_deg,measured_bucket_deg,setpoint_swing_deg,"
    "setpoint_boom_deg,setpoint_stick_deg,setpoint_bucket_deg,cmd_reach,cmd_swing,cmd_lift,cmd_curl,commanded_x_mm,"
    "commanded_y_mm,commanded_z_mm,filtered_x_mm,filtered_y_mm,filtered_z_mm,clearance_boom_mm,clearance_bucket_mm,"
    "clearance_min_mm,mode,lambda_x,lambda_y,lambda_z,status,fault,voxel_reads,contact_spheres,clearance_passes,"
    "teeth_x_m,teeth_y_m,teeth_z_m,link_state,link_age_ms,link_sequence,link_good,link_corruption,link_repetition,"
    "link_loss,link_wrong_order,link_insertion,link_delay,link_masquerade,link_addressing\n";

std::string Row(int cycle, const std::string& mode, const std::string& fault, const std::string& age) {
  return std::to_string(cycle) + "," + std::to_string(cycle * 0.01) +
         ",\"a, quoted\"\"phase\",0,10,-80,70,0,10,-80,70,100,0,0,0,1,2,3,1,2,3,500.5,80," + "80," + mode +
         ",1,1,0,running," + fault + ",10,0,1,5,0,-1,ok," + age + ",3,3,0,0,0,0,0,0,0,0\n";
}

TEST(StationReplay, ReadsTheSimulatorsLogAndFindsContactsAndFaults) {
  const std::string text = std::string(kHeader) + Row(0, "free", "none", "") + Row(1, "slid", "none", "10") +
                           Row(2, "slid", "none", "10") + Row(3, "free", "link_timeout", "210");
  const Recording r = ParseCycleCsv(text, "log.csv", 5);
  ASSERT_EQ(4u, r.samples.size());
  EXPECT_FALSE(r.samples[0].link_age_ms.has_value());
  EXPECT_DOUBLE_EQ(10.0, *r.samples[1].link_age_ms);
  ASSERT_EQ(2u, r.samples[0].clearance_mm.size());
  EXPECT_DOUBLE_EQ(500.5, r.samples[0].clearance_mm[0]);
  EXPECT_EQ(100, r.samples[0].command[0]);
  EXPECT_NEAR(10.0, r.samples[0].measured.q[1].raw * 360.0 / 4294967296.0, 1e-6);
  const nlohmann::json events = ReplayEvents(r);
  ASSERT_EQ(2u, events.size());
  EXPECT_EQ("contact", events[0]["kind"]);
  EXPECT_EQ(1, events[0]["i"]);
  EXPECT_EQ("fault", events[1]["kind"]);
  EXPECT_EQ(3, events[1]["i"]);
}

TEST(StationReplay, ALogsZoneColumnsAreReadAndChecked) {
  std::string header = kHeader;
  header.insert(header.size() - 1, ",zone_boom,zone_bucket");
  std::string row = Row(0, "free", "none", "");
  row.insert(row.size() - 1, ",clear,warning");
  const Recording r = ParseCycleCsv(header + row, "log.csv", 5);
  ASSERT_EQ(r.samples[0].zones, (std::vector<std::string>{"clear", "warning"}));
  std::string bad = Row(0, "free", "none", "");
  bad.insert(bad.size() - 1, ",clear,red");
  try {
    ParseCycleCsv(header + bad, "log.csv", 5);
    ADD_FAILURE() << "accepted a zone \"red\"";
  } catch (const tools::ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2, column zone_bucket"), std::string::npos) << e.what();
  }
}

TEST(StationReplay, ReadsTheSelfClearanceColumnsWhenTheLogHasThem) {
  std::string header = kHeader;
  header.insert(header.size() - 1, ",self_clearance_mm,self_pair");
  std::string with = Row(0, "stuck", "none", "");
  with.insert(with.size() - 1, ",123.5,bucket/house");
  std::string without = Row(1, "free", "none", "");
  without.insert(without.size() - 1, ",,");
  const Recording r = ParseCycleCsv(header + with + without, "log.csv", 5);
  ASSERT_EQ(2u, r.samples.size());
  ASSERT_TRUE(r.samples[0].self_clearance_mm.has_value());
  EXPECT_DOUBLE_EQ(123.5, *r.samples[0].self_clearance_mm);
  EXPECT_EQ("bucket/house", r.samples[0].self_pair);
  EXPECT_FALSE(r.samples[1].self_clearance_mm.has_value()) << "no pair configured";
  // An older log without the columns reads as before.
  EXPECT_FALSE(ParseCycleCsv(std::string(kHeader) + Row(0, "free", "none", ""), "log.csv", 5)
                   .samples[0]
                   .self_clearance_mm.has_value());
  EXPECT_EQ("bucket/house", SelfPairName(9));  // (1, 4) in triangular order
  EXPECT_EQ("stick/tracks", SelfPairName(2));
  EXPECT_EQ("", SelfPairName(0xFF));
}

TEST(StationReplay, HostileLogsAreRefusedNamingTheLineAndColumn) {
  const auto error = [](const std::string& text) {
    try {
      ParseCycleCsv(text, "log.csv", 5);
    } catch (const tools::ToolError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error(kHeader).find("no samples"), std::string::npos);
  std::string row = Row(0, "free", "none", "");
  EXPECT_NE(error(kHeader + row.replace(row.find(",10,"), 4, ",1e99,")).find("line 2, column measured_boom_deg"),
            std::string::npos);
  EXPECT_NE(error(std::string(kHeader) + "1,2,3\n").find("too few fields"), std::string::npos);
  EXPECT_NE(error("cycle,time_s\n1,0\n").find("expected a column"), std::string::npos);
  row = Row(0, "free", "none", "nan");
  EXPECT_NE(error(kHeader + row).find("link_age_ms"), std::string::npos);
}

TEST(StationWeb, ServesOnlyThePagesFoldersAndThreeJs) {
  EXPECT_EQ("/w/app/index.html", StaticPath("/w", "/").value());
  EXPECT_EQ("/w/app/main.js", StaticPath("/w", "/main.js").value());
  EXPECT_EQ("/w/node_modules/three/build/three.module.js",
            StaticPath("/w", "/vendor/three/build/three.module.js").value());
  for (const char* bad : {"", "main.js", "/../etc/passwd", "/vendor/three/package.json", "/a//b", "/a%2e%2e/b",
                          "/vendor/three/../puppeteer-core/x.js", "/a b", "/a\\b"}) {
    EXPECT_FALSE(StaticPath("/w", bad).has_value()) << bad;
  }
  EXPECT_EQ("text/javascript; charset=utf-8", ContentType("/x/y.js"));
}

TEST(StationSite, ObstaclesAndStencilsBecomeOneGltfNodeEach) {
  const char* json = R"({"format": "stickslip-site/1", "name": "t",
    "grid": {"origin": [-5, -5, -3], "extent": [10, 10, 6], "voxel": 0.2, "code_step": 0.016},
    "machine": {"position": [0, 0, 0], "heading_deg": 0}, "soil": {"surface_z": 0},
    "obstacles": [
      {"type": "box", "name": "block", "position": [2, 0, 0.5], "size": [1, 1, 1]},
      {"type": "corner", "name": "corner", "position": [3, 0, 0], "heading_deg": 0, "length": 2, "width": 2,
       "depth": 1, "height": 0, "thickness": 0.4}]})";
  const tools::site::Site site = tools::site::ParseSite(json, "t.json", ".");
  const nlohmann::json g = SiteGltf(site);
  EXPECT_EQ("2.0", g["asset"]["version"]);
  ASSERT_EQ(2u, g["nodes"].size());
  EXPECT_EQ("block", g["nodes"][0]["name"]);
  EXPECT_FALSE(g["nodes"][0]["extras"]["stencil"].get<bool>());
  EXPECT_TRUE(g["nodes"][1]["extras"]["stencil"].get<bool>());
  // A box: 12 triangles, 36 flat-shaded vertices, within its own bounds.
  const nlohmann::json& a = g["accessors"][0];
  EXPECT_EQ(36, a["count"]);
  EXPECT_DOUBLE_EQ(1.5, a["min"][0].get<double>());
  EXPECT_DOUBLE_EQ(2.5, a["max"][0].get<double>());
  EXPECT_DOUBLE_EQ(1.0, a["max"][2].get<double>());
  std::size_t bytes = 0;
  for (const auto& v : g["bufferViews"]) bytes += v["byteLength"].get<std::size_t>();
  EXPECT_EQ(g["buffers"][0]["byteLength"].get<std::size_t>(), bytes);
  const std::string uri = g["buffers"][0]["uri"];
  EXPECT_EQ((bytes + 2) / 3 * 4, uri.size() - uri.find(',') - 1);
}

}  // namespace
