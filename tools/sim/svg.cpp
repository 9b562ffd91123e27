#include "tools/sim/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tools/common/tool_error.hpp"

namespace tools::sim::svg {

std::string Num(double v) {
  if (!std::isfinite(v)) throw ToolError("svg", "", "non-finite coordinate in a picture");
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s(buf);
  // Trim trailing zeros to keep files small: "12.50" -> "12.5", "3.00" -> "3".
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

std::string Escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // Control characters are not allowed in XML 1.0 text.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

Frame::Frame(Range x_m, Range y_m, double left_px, double top_px, double width_px, double height_px, bool equal_scale)
    : x_(x_m), y_(y_m), left_px_(left_px), top_px_(top_px), width_px_(width_px), height_px_(height_px) {
  if (!(x_.Span() > 0) || !std::isfinite(x_.Span())) x_ = {x_.lo - 0.5, x_.lo + 0.5};
  if (!(y_.Span() > 0) || !std::isfinite(y_.Span())) y_ = {y_.lo - 0.5, y_.lo + 0.5};
  if (!std::isfinite(x_.lo) || !std::isfinite(y_.lo)) throw ToolError("svg", "", "non-finite picture extent");
  sx_ = width_px_ / x_.Span();
  sy_ = height_px_ / y_.Span();
  if (equal_scale) {
    const double s = std::min(sx_, sy_);
    // Widen the world box on the axis that had room to spare, keeping it centred.
    const double wx = width_px_ / s, wy = height_px_ / s;
    const double cx = 0.5 * (x_.lo + x_.hi), cy = 0.5 * (y_.lo + y_.hi);
    x_ = {cx - 0.5 * wx, cx + 0.5 * wx};
    y_ = {cy - 0.5 * wy, cy + 0.5 * wy};
    sx_ = sy_ = s;
  }
}

Document::Document(double width_px, double height_px, const std::string& title)
    : width_px_(width_px), height_px_(height_px), title_(title) {}

void Document::Rect(double x, double y, double w, double h, const std::string& style) {
  body_ += "<rect x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" width=\"" + Num(w) + "\" height=\"" + Num(h) + "\" " +
           style + "/>\n";
}

void Document::Circle(double cx, double cy, double r, const std::string& style) {
  body_ += "<circle cx=\"" + Num(cx) + "\" cy=\"" + Num(cy) + "\" r=\"" + Num(r) + "\" " + style + "/>\n";
}

void Document::Line(double x1, double y1, double x2, double y2, const std::string& style) {
  body_ += "<line x1=\"" + Num(x1) + "\" y1=\"" + Num(y1) + "\" x2=\"" + Num(x2) + "\" y2=\"" + Num(y2) + "\" " +
           style + "/>\n";
}

void Document::Polyline(const std::vector<std::pair<double, double>>& points, const std::string& style) {
  if (points.size() < 2) return;
  std::string pts;
  pts.reserve(points.size() * 14);
  for (const auto& [x, y] : points) {
    if (!pts.empty()) pts += ' ';
    pts += Num(x) + "," + Num(y);
  }
  body_ += "<polyline points=\"" + pts + "\" " + style + "/>\n";
}

void Document::Path(const std::string& d, const std::string& style) {
  if (d.empty()) return;
  body_ += "<path d=\"" + d + "\" " + style + "/>\n";
}

void Document::Text(double x, double y, const std::string& text, double size_px, const std::string& anchor,
                    const std::string& extra) {
  body_ += "<text x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" font-size=\"" + Num(size_px) + "\" text-anchor=\"" +
           Escape(anchor) + "\"" + (extra.empty() ? "" : " " + extra) + ">" + Escape(text) + "</text>\n";
}

void Document::BeginGroup(const std::string& attributes) {
  body_ += "<g" + (attributes.empty() ? std::string() : " " + attributes) + ">\n";
  ++open_groups_;
}

void Document::EndGroup() {
  if (open_groups_ == 0) throw ToolError("svg", "", "EndGroup without BeginGroup");
  body_ += "</g>\n";
  --open_groups_;
}

void Document::AddDef(const std::string& element) { defs_ += element + "\n"; }

void Document::ClipToFrame(const std::string& id, const Frame& f) {
  defs_ += "<clipPath id=\"" + Escape(id) + "\"><rect x=\"" + Num(f.LeftPx()) + "\" y=\"" + Num(f.TopPx()) +
           "\" width=\"" + Num(f.WidthPx()) + "\" height=\"" + Num(f.HeightPx()) + "\"/></clipPath>\n";
}

void Document::Title(const std::string& text) { Text(width_px_ / 2, 24, text, 16, "middle", "font-weight=\"bold\""); }

std::string Document::Finish() const {
  if (open_groups_ != 0) throw ToolError("svg", "", "unbalanced groups in a picture");
  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + Num(width_px_) + "\" height=\"" +
         Num(height_px_) + "\" viewBox=\"0 0 " + Num(width_px_) + " " + Num(height_px_) +
         "\" font-family=\"sans-serif\">\n";
  out += "<title>" + Escape(title_) + "</title>\n";
  if (!defs_.empty()) out += "<defs>\n" + defs_ + "</defs>\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + Num(width_px_) + "\" height=\"" + Num(height_px_) + "\" fill=\"white\"/>\n";
  out += body_;
  out += "</svg>\n";
  return out;
}

void PathBuilder::MoveTo(double x, double y) { d_ += (d_.empty() ? "M" : " M") + Num(x) + " " + Num(y); }
void PathBuilder::LineTo(double x, double y) { d_ += " L" + Num(x) + " " + Num(y); }
void PathBuilder::Close() { d_ += " Z"; }

double NiceStep(double span, int target_ticks) {
  if (!(span > 0) || !std::isfinite(span) || target_ticks < 1) return 1.0;
  const double raw = span / target_ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double nice = f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10;
  return nice * mag;
}

namespace {

std::string TickLabel(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 6), v);
  std::string s(buf);
  if (s.starts_with("-") && std::stod(s) == 0) s = s.substr(1);
  return s;
}

}  // namespace

void DrawAxes(Document& doc, const Frame& f, const std::string& x_label, const std::string& y_label) {
  const double l = f.LeftPx(), t = f.TopPx(), w = f.WidthPx(), h = f.HeightPx();
  doc.Rect(l, t, w, h, R"(fill="none" stroke="#222" stroke-width="1")");
  const std::string tick_style = R"(stroke="#222" stroke-width="1")";
  const std::string grid_style = R"(stroke="#ccc" stroke-width="0.5" stroke-dasharray="2,3")";
  {
    const double step = NiceStep(f.XRange().Span(), 8);
    for (double v = std::ceil(f.XRange().lo / step) * step; v <= f.XRange().hi + 1e-9 * step; v += step) {
      const double x = f.X(v);
      doc.Line(x, t, x, t + h, grid_style);
      doc.Line(x, t + h, x, t + h + 5, tick_style);
      doc.Text(x, t + h + 17, TickLabel(v, step), 11, "middle");
    }
  }
  {
    const double step = NiceStep(f.YRange().Span(), 6);
    for (double v = std::ceil(f.YRange().lo / step) * step; v <= f.YRange().hi + 1e-9 * step; v += step) {
      const double y = f.Y(v);
      doc.Line(l, y, l + w, y, grid_style);
      doc.Line(l - 5, y, l, y, tick_style);
      doc.Text(l - 8, y + 4, TickLabel(v, step), 11, "end");
    }
  }
  doc.Text(l + w / 2, t + h + 36, x_label, 12, "middle");
  const double yl_x = l - 48, yl_y = t + h / 2;
  doc.Text(yl_x, yl_y, y_label, 12, "middle", "transform=\"rotate(-90 " + Num(yl_x) + " " + Num(yl_y) + ")\"");
}

void DrawLegend(Document& doc, double x, double y, const std::vector<LegendEntry>& entries, double width) {
  if (entries.empty()) return;
  const double row = 16;
  const double height = 8 + row * static_cast<double>(entries.size());
  doc.Rect(x, y, width, height, R"(fill="white" fill-opacity="0.9" stroke="#444" stroke-width="0.8")");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = y + 4 + row * (static_cast<double>(i) + 0.5);
    const std::string colour = Escape(e.colour);
    const std::string op = Num(e.opacity);
    switch (e.kind) {
      case LegendEntry::Kind::kLine:
        doc.Line(x + 6, cy, x + 30, cy, "stroke=\"" + colour + "\" stroke-width=\"2\" stroke-opacity=\"" + op + "\"");
        break;
      case LegendEntry::Kind::kDashed:
        doc.Line(x + 6, cy, x + 30, cy,
                 "stroke=\"" + colour + "\" stroke-width=\"2\" stroke-dasharray=\"4,3\" stroke-opacity=\"" + op + "\"");
        break;
      case LegendEntry::Kind::kFill:
        doc.Rect(x + 6, cy - 5, 24, 10,
                 "fill=\"" + colour + "\" fill-opacity=\"" + op + "\" stroke=\"#444\" stroke-width=\"0.5\"");
        break;
      case LegendEntry::Kind::kCircle:
        doc.Circle(x + 18, cy, 5,
                   "fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.5\" stroke-opacity=\"" + op + "\"");
        break;
    }
    doc.Text(x + 36, cy + 4, e.label, 11);
  }
}

std::string RampColour(double t) {
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0);
  // Three stops: (255, 237, 160) -> (240, 120, 40) -> (128, 0, 38).
  const double stops[3][3] = {{255, 237, 160}, {240, 120, 40}, {128, 0, 38}};
  const double u = t * 2;
  const int i = u >= 1 ? 1 : 0;
  const double f = u - i;
  char buf[8];
  int c[3];
  for (int k = 0; k < 3; ++k) c[k] = static_cast<int>(std::lround(stops[i][k] + (stops[i + 1][k] - stops[i][k]) * f));
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0] & 0xff, c[1] & 0xff, c[2] & 0xff);
  return buf;
}

}  // namespace tools::sim::svg
