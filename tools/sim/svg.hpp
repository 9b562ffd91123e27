// A small, self-contained SVG writer for the simulator's pictures: a page,
// plot frames that map metres to pixels (y up, equal scale when asked),
// axes with metre ticks, a legend, and escaped text. Every coordinate is
// checked finite, so a picture is either well-formed or not written at all.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace tools::sim::svg {

// Formats a pixel coordinate with two decimals; throws ToolError on a
// non-finite value (a NaN would make the file unreadable).
std::string Num(double v);
// Escapes &, <, >, " and ' for text and attribute values.
std::string Escape(const std::string& text);

struct Range {
  double lo = 0, hi = 1;
  double Span() const { return hi - lo; }
};

// World rectangle -> pixel rectangle. With equal_scale the world box is
// widened on one axis so a metre is the same length in x and y (circles stay
// round), centred in the pixel rectangle.
class Frame {
 public:
  Frame(Range x_m, Range y_m, double left_px, double top_px, double width_px, double height_px, bool equal_scale);
  double X(double x_m) const { return left_px_ + (x_m - x_.lo) * sx_; }
  double Y(double y_m) const { return top_px_ + height_px_ - (y_m - y_.lo) * sy_; }
  double Length(double m) const { return m * sx_; }  // x scale; equal to y scale when equal_scale
  double ScaleX() const { return sx_; }
  double ScaleY() const { return sy_; }
  const Range& XRange() const { return x_; }
  const Range& YRange() const { return y_; }
  double LeftPx() const { return left_px_; }
  double TopPx() const { return top_px_; }
  double WidthPx() const { return width_px_; }
  double HeightPx() const { return height_px_; }

 private:
  Range x_, y_;
  double left_px_, top_px_, width_px_, height_px_;
  double sx_ = 1, sy_ = 1;
};

// Collects elements and produces the file text. Styles are raw attribute
// strings the caller composes (e.g. R"(fill="none" stroke="#333")").
class Document {
 public:
  Document(double width_px, double height_px, const std::string& title);

  void Rect(double x_px, double y_px, double w_px, double h_px, const std::string& style);
  void Circle(double cx_px, double cy_px, double r_px, const std::string& style);
  void Line(double x1, double y1, double x2, double y2, const std::string& style);
  void Polyline(const std::vector<std::pair<double, double>>& points_px, const std::string& style);
  // d must come from PathBuilder (or be otherwise valid path data).
  void Path(const std::string& d, const std::string& style);
  // anchor: "start", "middle" or "end".
  void Text(double x_px, double y_px, const std::string& text, double size_px, const std::string& anchor = "start",
            const std::string& extra = "");
  void BeginGroup(const std::string& attributes);
  void EndGroup();
  // Raw element text for <defs> (patterns, gradients).
  void AddDef(const std::string& element);
  // A clip path with this id covering the frame's plot area.
  void ClipToFrame(const std::string& id, const Frame& frame);
  // Title line at the top of the page.
  void Title(const std::string& text);
  // Text of the finished document. Throws ToolError if groups are unbalanced.
  std::string Finish() const;

 private:
  double width_px_, height_px_;
  std::string title_;
  std::string body_;
  std::string defs_;
  int open_groups_ = 0;
};

// Accumulates path data ("M x y L x y ... Z") in pixels.
class PathBuilder {
 public:
  void MoveTo(double x, double y);
  void LineTo(double x, double y);
  void Close();
  bool Empty() const { return d_.empty(); }
  const std::string& Data() const { return d_; }

 private:
  std::string d_;
};

// Frame border, ticks at "nice" metre steps, tick labels and axis labels.
void DrawAxes(Document& doc, const Frame& frame, const std::string& x_label, const std::string& y_label);

struct LegendEntry {
  enum class Kind { kLine, kFill, kCircle, kDashed };
  Kind kind = Kind::kLine;
  std::string colour;
  std::string label;
  double opacity = 1.0;
};

// A boxed legend with its top-left corner at (x_px, y_px).
void DrawLegend(Document& doc, double x_px, double y_px, const std::vector<LegendEntry>& entries,
                double width_px = 190);

// A step of 1, 2 or 5 × 10^n giving about `target_ticks` ticks over span.
double NiceStep(double span, int target_ticks);

// Colour ramp for a value in [0, 1] (light yellow -> dark red).
std::string RampColour(double t);

}  // namespace tools::sim::svg
