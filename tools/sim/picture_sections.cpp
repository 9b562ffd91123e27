#include "tools/sim/picture_sections.hpp"

#include "tools/common/tool_error.hpp"

namespace tools::sim::picture {

Classifier::Classifier(const site::Site& site, const SoilModel& soil)
    : site_(site), soil_(soil), obstacles_(site.AllObstacles()) {
  for (const site::Obstacle* o : obstacles_) {
    if (!o) throw ToolError(site.path, "obstacles", "null obstacle");
    bounds_.push_back(o->Bounds());
  }
}

Cell Classifier::At(const Vec3& p) const {
  bool other = false;
  for (std::size_t i = 0; i < bounds_.size(); ++i) {
    const mesh::Aabb& b = bounds_[i];
    constexpr double kPad = 1e-9;
    if (p.x < b.min.x - kPad || p.x > b.max.x + kPad || p.y < b.min.y - kPad || p.y > b.max.y + kPad ||
        p.z < b.min.z - kPad || p.z > b.max.z + kPad) {
      continue;
    }
    if (!obstacles_[i]->Inside(p)) continue;
    if (obstacles_[i]->IsStencil()) return Dug(p) ? kBeyond : kStencil;
    other = true;
  }
  if (other) return kOther;
  const std::optional<double> h = soil_.InitialZAt(p.x, p.y);
  if (h && p.z <= *h && site_.InDigVolume(p)) return Dug(p) ? kTargetDug : kTarget;
  return kNone;
}

bool Classifier::Dug(const Vec3& p) const {
  const std::optional<double> h0 = soil_.InitialZAt(p.x, p.y), h1 = soil_.ZAt(p.x, p.y);
  return h0 && h1 && p.z > *h1 && p.z <= *h0;
}

std::string CellFill(Cell c) {
  switch (c) {
    case kStencil: return std::string("fill=\"") + kStencilColour + "\"";
    case kOther: return std::string("fill=\"") + kOtherColour + "\"";
    case kTarget: return std::string("fill=\"") + kTargetColour + "\"";
    case kTargetDug: return std::string("fill=\"") + kTargetDugColour + "\"";
    case kBeyond: return std::string("fill=\"") + kBeyondFill + "\"";
    case kNone: break;
  }
  return "fill=\"none\"";
}

void AddPoint(Points& pts, double x, double y) {
  if (!pts.empty()) {
    const double dx = x - pts.back().first, dy = y - pts.back().second;
    if (dx * dx + dy * dy < 0.36) return;
  }
  pts.emplace_back(x, y);
}

void DrawProfiles(svg::Document& doc, const std::vector<Points>& initial, const std::vector<Points>& final_) {
  for (const Points& p : initial) {
    doc.Polyline(p, std::string("fill=\"none\" stroke=\"") + kInitialSoilColour +
                        "\" stroke-width=\"1.6\" stroke-dasharray=\"6,4\"");
  }
  for (const Points& p : final_) {
    doc.Polyline(p, std::string("fill=\"none\" stroke=\"") + kFinalSoilColour + "\" stroke-width=\"1.4\"");
  }
}

}  // namespace tools::sim::picture
