#include "core/classify/classification_preprocessing.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/mocap/invalid_trial.h"
#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

double read_number(const std::map<std::string, std::string>& m, const std::string& key, double fallback) {
  const auto it = m.find(key);
  if (it == m.end()) return fallback;
  try {
    std::size_t used = 0;
    const double v = std::stod(it->second, &used);
    if (used != it->second.size() || !std::isfinite(v)) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument("metadata '" + key + "' is not a number: '" + it->second + "'");
  }
}

}  // namespace

void ClassificationPreprocessing::write_metadata(std::map<std::string, std::string>& m) const {
  m["preprocessing.spikes"] = spikes.enabled ? "1" : "0";
  m["preprocessing.spike_max_speed_mps"] = number(spikes.max_speed_mps);
  m["preprocessing.spike_max_s"] = number(spikes.max_spike_s);
  m["preprocessing.gap_max_s"] = number(gaps.max_gap_s);
  m["preprocessing.gap_method"] = gaps.method == GapMethod::kCubic ? "cubic" : "linear";
  m["preprocessing.gap_fill_edges"] = gaps.fill_edges ? "1" : "0";
  m["preprocessing.window_marker"] = window.marker;
  m["preprocessing.window_smoothing_s"] = number(window.position_smoothing_s);
  m["preprocessing.window_derivative_span_s"] = number(window.derivative_span_s);
  m["preprocessing.window_start_speed_mps"] = number(window.start_speed_mps);
  m["preprocessing.window_stop_speed_mps"] = number(window.stop_speed_mps);
  m["preprocessing.window_min_duration_s"] = number(window.min_duration_s);
  m["preprocessing.window_merge_gap_s"] = number(window.merge_gap_s);
  m["preprocessing.sampling_frames"] = std::to_string(sampling.frames);
  m["preprocessing.sampling_step_s"] = number(sampling.step_s);
  if (point_set != PointSet::kMarkers) m["preprocessing.point_set"] = to_string(point_set);
}

ClassificationPreprocessing ClassificationPreprocessing::from_metadata(const std::map<std::string, std::string>& m) {
  ClassificationPreprocessing p;
  p.spikes.enabled = read_number(m, "preprocessing.spikes", p.spikes.enabled ? 1 : 0) != 0;
  p.spikes.max_speed_mps = read_number(m, "preprocessing.spike_max_speed_mps", p.spikes.max_speed_mps);
  p.spikes.max_spike_s = read_number(m, "preprocessing.spike_max_s", p.spikes.max_spike_s);
  if (!(p.spikes.max_speed_mps > 0) || !(p.spikes.max_spike_s > 0))
    throw std::invalid_argument(
        "metadata 'preprocessing.spike_max_speed_mps' and 'preprocessing.spike_max_s' must be > 0");
  p.gaps.max_gap_s = read_number(m, "preprocessing.gap_max_s", p.gaps.max_gap_s);
  if (auto it = m.find("preprocessing.gap_method"); it != m.end()) {
    if (it->second == "cubic") {
      p.gaps.method = GapMethod::kCubic;
    } else if (it->second == "linear") {
      p.gaps.method = GapMethod::kLinear;
    } else {
      throw std::invalid_argument("metadata 'preprocessing.gap_method' must be cubic or linear, not '" + it->second +
                                  "'");
    }
  }
  p.gaps.fill_edges = read_number(m, "preprocessing.gap_fill_edges", p.gaps.fill_edges ? 1 : 0) != 0;
  if (auto it = m.find("preprocessing.window_marker"); it != m.end()) p.window.marker = it->second;
  p.window.position_smoothing_s = read_number(m, "preprocessing.window_smoothing_s", p.window.position_smoothing_s);
  p.window.derivative_span_s = read_number(m, "preprocessing.window_derivative_span_s", p.window.derivative_span_s);
  p.window.start_speed_mps = read_number(m, "preprocessing.window_start_speed_mps", p.window.start_speed_mps);
  p.window.stop_speed_mps = read_number(m, "preprocessing.window_stop_speed_mps", p.window.stop_speed_mps);
  p.window.min_duration_s = read_number(m, "preprocessing.window_min_duration_s", p.window.min_duration_s);
  p.window.merge_gap_s = read_number(m, "preprocessing.window_merge_gap_s", p.window.merge_gap_s);
  const double frames = read_number(m, "preprocessing.sampling_frames", static_cast<double>(p.sampling.frames));
  if (frames < 1 || frames > 100000 || frames != std::floor(frames)) {
    throw std::invalid_argument("metadata 'preprocessing.sampling_frames' must be a positive integer");
  }
  p.sampling.frames = static_cast<int64_t>(frames);
  p.sampling.step_s = read_number(m, "preprocessing.sampling_step_s", p.sampling.step_s);
  if (!(p.sampling.step_s > 0)) throw std::invalid_argument("metadata 'preprocessing.sampling_step_s' must be > 0");
  if (auto it = m.find("preprocessing.point_set"); it != m.end()) {
    try {
      p.point_set = parse_point_set(it->second);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("metadata 'preprocessing.point_set': ") + e.what());
    }
  }
  return p;
}

PreparedSequence prepare_for_classification(const Trial& raw, const ClassificationPreprocessing& preprocessing,
                                            const MarkerAliases& aliases) {
  if (!(raw.frame_rate_hz > 0) || !std::isfinite(raw.frame_rate_hz)) {
    throw InvalidTrial("trial '" + raw.id + "': frame rate must be > 0");
  }
  if (raw.frames < 2) throw InvalidTrial("trial '" + raw.id + "': needs at least 2 frames");
  PreparedSequence p;
  p.canonical = map_to_canonical_markers(raw, aliases).trial;
  require_markers(p.canonical);
  remove_spikes(p.canonical, preprocessing.spikes);
  fill_gaps(p.canonical, preprocessing.gaps);
  p.window = motion_window(p.canonical, preprocessing.window);
  p.sampled = sample_classification(p.canonical, p.window, preprocessing.sampling);
  for (int64_t f = 0; f < p.sampled.frames; ++f) {
    for (int64_t m = 0; m < p.sampled.markers(); ++m) {
      if (!p.sampled.present(f, m)) {
        throw RejectedTrial(
            raw.id, p.sampled.marker_names[static_cast<std::size_t>(m)],
            "a gap longer than " + std::to_string(preprocessing.gaps.max_gap_s) + " s is left at a sampled frame");
      }
    }
  }
  p.features = to_feature_matrix(p.sampled);
  return p;
}

FeatureMatrix sampled_window_features(const Trial& window, int64_t frames) {
  if (window.frames != frames) {
    throw InvalidTrial("a sampled window must have " + std::to_string(frames) + " frames, not " +
                       std::to_string(window.frames));
  }
  const Trial canonical = map_to_canonical_markers(window).trial;
  for (int64_t f = 0; f < canonical.frames; ++f) {
    for (int64_t m = 0; m < kMarkerCount; ++m) {
      if (!canonical.present(f, m)) {
        throw InvalidTrial("sampled window: marker " + std::string(kMarkerNames[static_cast<std::size_t>(m)]) +
                           " missing at frame " + std::to_string(f));
      }
    }
  }
  return to_feature_matrix(canonical);
}

}  // namespace motion
