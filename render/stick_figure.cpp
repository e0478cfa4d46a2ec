#include "render/stick_figure.h"

#include <stdexcept>

#include "core/mocap/naming/markers.h"

namespace motion::render {
namespace {

std::string join(const std::vector<std::string>& names, std::size_t limit = 8) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < limit; ++i) s += (i ? " " : "") + names[i];
  if (names.size() > limit) s += " ... (" + std::to_string(names.size()) + ")";
  return s;
}

std::optional<Eigen::Vector3d> marker_at(const Trial& t, int64_t frame, int64_t marker) {
  if (marker < 0 || !t.present(frame, marker)) return std::nullopt;
  return Eigen::Vector3d(t.at(frame, marker, 0), t.at(frame, marker, 1), t.at(frame, marker, 2));
}

// The mean of the named markers, if all are present.
std::optional<Eigen::Vector3d> mean_of(const Trial& t, int64_t frame, std::initializer_list<const char*> names) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const char* n : names) {
    const auto p = marker_at(t, frame, t.marker_index(n));
    if (!p) return std::nullopt;
    sum += *p;
  }
  return sum / static_cast<double>(names.size());
}

}  // namespace

const std::vector<BoneSpec>& stick_figure_bones() {
  static const std::vector<BoneSpec> bones = {
      {"LFHD", "RFHD"}, {"RFHD", "RBHD"}, {"RBHD", "LBHD"}, {"LBHD", "LFHD"},  // head
      {"C7", "LSHO"},   {"C7", "RSHO"},                                        // shoulders
      {"LSHO", "LHND"}, {"RSHO", "RHND"},                                      // arms
      {"LSHO", "LASI"}, {"RSHO", "RASI"},                                      // torso sides
      {"LASI", "RASI"}, {"RASI", "RPSI"}, {"RPSI", "LPSI"}, {"LPSI", "LASI"},  // waist
      {"LASI", "LTOE"}, {"RASI", "RTOE"},                                      // legs
      {"head", "C7"},   {"C7", "pelvis"},                                      // inferred neck and spine
  };
  return bones;
}

double bowl_radius_for_size(const std::string& size) {
  if (size == "S") return 0.122 / 2;
  if (size == "M") return 0.202 / 2;
  if (size == "L") return 0.28 / 2;
  if (size == "XL") return 0.36 / 2;
  return 0.10;
}

std::string FigureSource::summary() const {
  const std::string id = trial.id.empty() ? "trial" : "trial '" + trial.id + "'";
  if (!skeleton)
    return id + ": none of its " + std::to_string(trial.markers()) +
           " markers maps to the canonical set; drawing them as dots without bones";
  std::string s = id + ": drawing " + std::to_string(drawn.size()) + " of the 16 canonical markers";
  if (!missing.empty()) s += "; missing " + join(missing);
  if (!unused.empty()) s += "; not drawn (no canonical name): " + join(unused);
  return s;
}

FigureSource figure_source(const Trial& raw, const MarkerAliases& aliases) {
  const std::string id = raw.id.empty() ? "trial" : "trial '" + raw.id + "'";
  if (raw.frames < 1) throw std::invalid_argument(id + " has no frames: nothing to draw");
  if (raw.markers() < 1) throw std::invalid_argument(id + " has no markers: nothing to draw");
  if (static_cast<int64_t>(raw.positions.size()) != raw.frames * raw.markers() * 3)
    throw std::invalid_argument(id + ": positions has " + std::to_string(raw.positions.size()) + " values, not " +
                                std::to_string(raw.frames * raw.markers() * 3));
  FigureSource s;
  s.bowl_radius_m = bowl_radius_for_size(raw.labels.size);
  MappedTrial mapped = map_to_canonical_markers(raw, aliases);
  for (std::size_t m = 0; m < mapped.report.sources.size(); ++m)
    if (!mapped.report.sources[m].empty()) s.drawn.emplace_back(kMarkerNames[m]);
  if (s.drawn.empty()) {
    s.skeleton = false;
    s.trial = raw;
    s.drawn = raw.marker_names;
    return s;
  }
  s.trial = std::move(mapped.trial);
  s.missing = std::move(mapped.report.missing);
  s.unused = std::move(mapped.report.unused);
  return s;
}

StickFigure stick_figure(const FigureSource& source, int64_t frame) {
  const Trial& t = source.trial;
  if (frame < 0 || frame >= t.frames)
    throw std::out_of_range("frame " + std::to_string(frame) + " is outside 0 .. " + std::to_string(t.frames - 1));
  StickFigure f;
  f.bowl_radius_m = source.bowl_radius_m;
  for (int64_t m = 0; m < t.markers(); ++m) {
    if (const auto p = marker_at(t, frame, m)) {
      f.markers.push_back(*p);
      f.marker_names.push_back(t.marker_names[static_cast<std::size_t>(m)]);
    }
  }
  if (!source.skeleton) return f;
  f.pelvis = mean_of(t, frame, {"LASI", "RASI", "LPSI", "RPSI"});
  f.head = mean_of(t, frame, {"LFHD", "RFHD", "LBHD", "RBHD"});
  f.bowl = marker_at(t, frame, t.marker_index("BOWL"));
  const auto point = [&](const std::string& name) -> std::optional<Eigen::Vector3d> {
    if (name == "pelvis") return f.pelvis;
    if (name == "head") return f.head;
    return marker_at(t, frame, t.marker_index(name));
  };
  for (const BoneSpec& b : stick_figure_bones()) {
    const auto a = point(b.from), c = point(b.to);
    if (!a || !c) continue;
    const bool inferred = std::string(b.from) == "pelvis" || std::string(b.from) == "head" ||
                          std::string(b.to) == "pelvis" || std::string(b.to) == "head";
    (inferred ? f.inferred_bones : f.bones).push_back({*a, *c});
  }
  return f;
}

}  // namespace motion::render
