// Classification and synthesis sampling of a motion window by linear
// interpolation in time; the method is described in sampling.h (report
// chapters 5.2 and 6).
#include "core/mocap/preprocessing/sampling.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

void check_window(const Trial& trial, const MotionWindow& w) {
  if (!(trial.frame_rate_hz > 0)) throw std::invalid_argument("sampling: trial '" + trial.id + "' has no frame rate");
  if (w.first_frame < 0 || w.last_frame < w.first_frame || w.last_frame >= trial.frames)
    throw std::invalid_argument("sampling: window [" + std::to_string(w.first_frame) + ", " +
                                std::to_string(w.last_frame) + "] is outside trial '" + trial.id + "' (" +
                                std::to_string(trial.frames) + " frames)");
  if (w.frame_rate_hz != trial.frame_rate_hz)
    throw std::invalid_argument("sampling: the window was found at another frame rate than trial '" + trial.id + "'");
}

}  // namespace

std::vector<double> classification_sample_times(const MotionWindow& window, const ClassificationSampling& options) {
  if (options.frames <= 0 || !(options.step_s > 0))
    throw std::invalid_argument("classification_sample_times: need frames > 0 and step_s > 0");
  std::vector<double> t(static_cast<std::size_t>(options.frames));
  const double c = window.centre_s();
  const double mid = 0.5 * static_cast<double>(options.frames - 1);
  for (int64_t i = 0; i < options.frames; ++i)
    t[static_cast<std::size_t>(i)] = c + (static_cast<double>(i) - mid) * options.step_s;
  return t;
}

std::vector<double> synthesis_sample_times(const MotionWindow& window, int64_t frames) {
  if (frames <= 0) throw std::invalid_argument("synthesis_sample_times: need frames > 0");
  std::vector<double> t(static_cast<std::size_t>(frames));
  const double start = window.start_s();
  const double end = window.end_s();
  for (int64_t i = 0; i < frames; ++i) {
    // The last sample is exactly `end` (no rounding drift past the window).
    t[static_cast<std::size_t>(i)] =
        frames == 1
            ? start
            : (i == frames - 1 ? end
                               : start + static_cast<double>(i) * (end - start) / static_cast<double>(frames - 1));
  }
  return t;
}

Trial sample_at_times(const Trial& trial, const std::vector<double>& times_s, double rate_hz) {
  if (!(trial.frame_rate_hz > 0))
    throw std::invalid_argument("sample_at_times: trial '" + trial.id + "' has no frame rate");
  if (trial.frames <= 0) throw std::invalid_argument("sample_at_times: trial '" + trial.id + "' has no frames");
  Trial out = Trial::empty(trial.marker_names, static_cast<int64_t>(times_s.size()), rate_hz);
  out.id = trial.id;
  out.labels = trial.labels;
  const int64_t last = trial.frames - 1;
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    const double x = times_s[i] * trial.frame_rate_hz;  // fractional frame index
    int64_t f0;
    double w;
    if (!(x > 0)) {  // before the first frame (or NaN time): hold the first frame
      f0 = 0;
      w = 0;
    } else if (x >= static_cast<double>(last)) {
      f0 = last;
      w = 0;
    } else {
      f0 = static_cast<int64_t>(std::floor(x));
      w = x - static_cast<double>(f0);
    }
    const auto row = static_cast<int64_t>(i);
    for (int64_t m = 0; m < trial.markers(); ++m) {
      if (w == 0) {
        for (int a = 0; a < 3; ++a) out.at(row, m, a) = trial.at(f0, m, a);
        continue;
      }
      for (int a = 0; a < 3; ++a) out.at(row, m, a) = (1 - w) * trial.at(f0, m, a) + w * trial.at(f0 + 1, m, a);
    }
  }
  return out;
}

Trial sample_classification(const Trial& trial, const MotionWindow& window, const ClassificationSampling& options) {
  check_window(trial, window);
  return sample_at_times(trial, classification_sample_times(window, options), 1.0 / options.step_s);
}

SynthesisSample sample_synthesis(const Trial& trial, const MotionWindow& window, int64_t frames) {
  check_window(trial, window);
  const double duration = window.duration_s();
  const double rate = duration > 0 && frames > 1 ? static_cast<double>(frames - 1) / duration : trial.frame_rate_hz;
  return {sample_at_times(trial, synthesis_sample_times(window, frames), rate), duration};
}

FeatureMatrix to_feature_matrix(const Trial& sequence) {
  FeatureMatrix x(sequence.frames, kFeatureCount);
  for (int m = 0; m < kMarkerCount; ++m) {
    const int64_t col = sequence.marker_index(std::string(kMarkerNames[static_cast<std::size_t>(m)]));
    if (col < 0)
      throw std::invalid_argument("to_feature_matrix: trial '" + sequence.id + "' has no " +
                                  std::string(kMarkerNames[static_cast<std::size_t>(m)]) + " marker");
    for (int64_t f = 0; f < sequence.frames; ++f)
      for (int a = 0; a < 3; ++a) x(f, 3 * m + a) = static_cast<float>(sequence.at(f, col, a));
  }
  return x;
}

Trial from_feature_matrix(const FeatureMatrix& features, double rate_hz, std::string id) {
  if (features.cols() != kFeatureCount)
    throw std::invalid_argument("from_feature_matrix: expected " + std::to_string(kFeatureCount) + " columns, got " +
                                std::to_string(features.cols()));
  Trial t = Trial::empty({kMarkerNames.begin(), kMarkerNames.end()}, features.rows(), rate_hz);
  t.id = std::move(id);
  for (int64_t f = 0; f < features.rows(); ++f)
    for (int m = 0; m < kMarkerCount; ++m)
      for (int a = 0; a < 3; ++a) t.at(f, m, a) = static_cast<double>(features(f, 3 * m + a));
  return t;
}

}  // namespace motion
