#include "tools/station/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "tools/common/tool_error.hpp"

namespace tools::station {
namespace {

constexpr double kBinaryPerDeg = 4294967296.0 / 360.0;

// One CSV line's fields (RFC 4180 quoting; no line breaks inside quotes: the simulator writes none).
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

class Row {
 public:
  Row(const std::string& name, std::size_t line, const std::map<std::string, std::size_t>& columns,
      std::vector<std::string> fields)
      : name_(name), line_(line), columns_(columns), fields_(std::move(fields)) {}

  bool Has(const std::string& column) const { return columns_.count(column) != 0; }
  const std::string& Text(const std::string& column) const {
    const auto it = columns_.find(column);
    if (it == columns_.end()) throw ToolError(name_, "header", "expected a column \"" + column + "\"");
    if (it->second >= fields_.size()) Fail(column, "the row has too few fields");
    return fields_[it->second];
  }
  double Number(const std::string& column, double lo, double hi) const {
    const std::string& t = Text(column);
    char* end = nullptr;
    const double v = t.empty() ? NAN : std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !(v >= lo && v <= hi)) {
      Fail(column, "expected a number in [" + Short(lo) + ", " + Short(hi) + "], found \"" + t + "\"");
    }
    return v;
  }
  std::optional<double> OptionalNumber(const std::string& column, double lo, double hi) const {
    if (Text(column).empty()) return std::nullopt;
    return Number(column, lo, hi);
  }
  [[noreturn]] void Fail(const std::string& column, const std::string& what) const {
    throw ToolError(name_, "line " + std::to_string(line_) + ", column " + column, what);
  }

 private:
  static std::string Short(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  }
  const std::string& name_;
  std::size_t line_;
  const std::map<std::string, std::size_t>& columns_;
  std::vector<std::string> fields_;
};

const char* const kJoints[4] = {"swing", "boom", "stick", "bucket"};
const char* const kAxes[4] = {"cmd_reach", "cmd_swing", "cmd_lift", "cmd_curl"};
const char* const kCounters[9] = {"link_good",  "link_corruption",  "link_repetition",
                                  "link_loss",  "link_wrong_order", "link_insertion",
                                  "link_delay", "link_masquerade",  "link_addressing"};

// The zone columns of a log.csv ("zone_<link>", the simulator's last columns), when it has them.
void ZonesFromRow(const Row& row, const std::vector<std::string>& zone_columns, ViewSample& s) {
  for (const std::string& c : zone_columns) {
    const std::string& z = row.Text(c);
    if (z != "clear" && z != "warning" && z != "stop" && z != "unknown") {
      row.Fail(c, "expected clear, warning, stop or unknown, found \"" + z + "\"");
    }
    s.zones.push_back(z);
  }
}

ViewSample SampleFromRow(const Row& row, const std::vector<std::string>& clearance_columns) {
  ViewSample s;
  s.cycle = static_cast<std::uint64_t>(row.Number("cycle", 0, 4294967295.0));
  s.time_s = row.Number("time_s", 0, 1e9);
  for (int j = 0; j < 4; ++j) {
    const double deg = row.Number(std::string("measured_") + kJoints[j] + "_deg", -360, 360);
    s.measured.q[j].raw = static_cast<std::int32_t>(std::llround(deg * kBinaryPerDeg));
  }
  for (int a = 0; a < 4; ++a)
    s.command[static_cast<std::size_t>(a)] = static_cast<int>(row.Number(kAxes[a], -1000, 1000));
  for (const std::string& c : clearance_columns) s.clearance_mm.push_back(row.Number(c, -1e7, 1e7));
  s.clearance_min_mm = row.Number("clearance_min_mm", -1e7, 1e7);
  s.outcome = row.Text("mode");
  s.lambda = {row.Number("lambda_x", 0, 1) != 0, row.Number("lambda_y", 0, 1) != 0, row.Number("lambda_z", 0, 1) != 0};
  s.status = row.Text("status");
  s.fault = row.Text("fault");
  s.link_state = row.Text("link_state");
  s.link_age_ms = row.OptionalNumber("link_age_ms", 0, 4294967.295);
  for (std::size_t c = 0; c < 9; ++c)
    s.counters[c] = static_cast<std::uint64_t>(row.Number(kCounters[c], 0, 4294967295.0));
  if (row.Has("self_pair")) {  // logs written before self-collision have neither column
    s.self_pair = row.Text("self_pair");
    if (s.self_pair.size() > 40) row.Fail("self_pair", "expected a pair name of at most 40 characters");
    if (!s.self_pair.empty()) s.self_clearance_mm = row.Number("self_clearance_mm", -1e7, 1e7);
  }
  for (const std::string* text : {&s.outcome, &s.status, &s.fault, &s.link_state}) {
    if (text->empty() || text->size() > 40)
      row.Fail("mode/status/fault/link_state", "expected a name of 1 to 40 characters");
  }
  return s;
}

void CheckRows(const std::string& name, std::size_t rows) {
  if (rows == 0) throw ToolError(name, "", "no samples: the recording is empty");
  if (rows > kMaxReplayRows) {
    throw ToolError(name, "", "more than " + std::to_string(kMaxReplayRows) + " samples: too long to replay");
  }
}

}  // namespace

Recording ParseCycleCsv(const std::string& text, const std::string& name, std::size_t link_count) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsv(line);
  std::map<std::string, std::size_t> columns;
  std::vector<std::string> clearance_columns;
  std::vector<std::string> zone_columns;
  for (std::size_t i = 0; i < header.size(); ++i) {
    columns[header[i]] = i;
    const std::string& h = header[i];
    if (h.rfind("zone_", 0) == 0) zone_columns.push_back(h);
    if (h.rfind("clearance_", 0) == 0 && h != "clearance_min_mm" && h != "clearance_passes") {
      clearance_columns.push_back(h);
    }
  }
  if (clearance_columns.size() > link_count) clearance_columns.resize(link_count);
  if (zone_columns.size() > link_count) zone_columns.resize(link_count);
  Recording r;
  r.name = name;
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    CheckRows(name, r.samples.size() + 1);
    const Row row(name, number, columns, SplitCsv(line));
    r.samples.push_back(SampleFromRow(row, clearance_columns));
    ZonesFromRow(row, zone_columns, r.samples.back());
  }
  CheckRows(name, r.samples.size());
  return r;
}

Recording ParseTlmLines(const std::string& text, const std::string& name, std::size_t link_count) {
  std::istringstream in(text);
  std::string line;
  Recording r;
  r.name = name;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("INC ", 0) == 0) {  // an entry of the incursion log
      IncursionRecord e;
      const std::string error = ParseIncursionLine(line, e);
      if (!error.empty()) throw ToolError(name, "line " + std::to_string(number), error);
      if (r.incursions.size() >= kMaxReplayRows) throw ToolError(name, "", "too many INC lines to replay");
      r.incursions.push_back(e);
      continue;
    }
    // A UART capture has the controller's log lines between the records.
    if (line.find("TLM ") == std::string::npos) continue;
    Telemetry t;
    const std::string error = DecodeTelemetryLine(line, t);
    if (!error.empty()) throw ToolError(name, "line " + std::to_string(number), error);
    CheckRows(name, r.samples.size() + 1);
    r.samples.push_back(FromTelemetry(t, link_count));
  }
  CheckRows(name, r.samples.size());
  return r;
}

Recording LoadRecording(const std::string& path, std::size_t link_count) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw ToolError(path, "", "cannot open the recording");
  const std::streamoff size = in.tellg();
  if (size <= 0 || static_cast<std::uint64_t>(size) > kMaxReplayBytes) {
    throw ToolError(path, "", "expected a recording of 1 byte to 512 MiB, found " + std::to_string(size) + " bytes");
  }
  in.seekg(0);
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), size);
  if (text.rfind("cycle,", 0) == 0) return ParseCycleCsv(text, path, link_count);
  if (text.find("TLM ") != std::string::npos) return ParseTlmLines(text, path, link_count);
  throw ToolError(path, "line 1", "expected the simulator's log.csv (a \"cycle,...\" header) or \"TLM <hex>\" lines");
}

nlohmann::json ReplayEvents(const Recording& r) {
  nlohmann::json events = nlohmann::json::array();
  bool contact = false, fault = false;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const ViewSample& s = r.samples[i];
    if (IsContact(s) && !contact)
      events.push_back({{"i", i}, {"t", s.time_s}, {"kind", "contact"}, {"what", s.outcome}});
    if (IsFault(s) && !fault) events.push_back({{"i", i}, {"t", s.time_s}, {"kind", "fault"}, {"what", s.fault}});
    contact = IsContact(s);
    fault = IsFault(s);
  }
  return events;
}

}  // namespace tools::station

namespace tools::station {

nlohmann::json ReplayIncursions(const Recording& r, const std::vector<std::string>& link_names) {
  nlohmann::json list = nlohmann::json::array();
  std::size_t stop = 0;
  double least_mm = 0, longest_s = 0;
  for (const IncursionRecord& e : r.incursions) {
    // The sample where it began: the first of its cycle (samples are in cycle order).
    long long at = -1;
    for (std::size_t i = 0; i < r.samples.size(); ++i) {
      if (r.samples[i].cycle == e.start_cycle) {
        at = static_cast<long long>(i);
        break;
      }
    }
    const double min_mm = static_cast<double>(e.min_clearance_um) * 1e-3;
    const double dur_s = static_cast<double>(e.duration_us) * 1e-6;
    least_mm = list.empty() ? min_mm : std::min(least_mm, min_mm);
    longest_s = std::max(longest_s, dur_s);
    stop += e.zone == "stop" ? 1 : 0;
    list.push_back({{"seq", e.sequence},
                    {"link", e.link},
                    {"name", e.link < link_names.size() ? link_names[e.link] : "link " + std::to_string(e.link)},
                    {"zone", e.zone},
                    {"t", static_cast<double>(e.start_time_us) * 1e-6},
                    {"dur", dur_s},
                    {"cycles", e.cycles},
                    {"min_mm", min_mm},
                    {"outcome", e.min_outcome},
                    {"open", e.open},
                    {"i", at}});
  }
  return {{"count", r.incursions.size()},
          {"warning", r.incursions.size() - stop},
          {"stop", stop},
          {"lost", r.incursions.empty() ? 0 : r.incursions.back().lost},
          {"least_mm", least_mm},
          {"longest_s", longest_s},
          {"list", list}};
}

}  // namespace tools::station
