// Irregular sample times to the nominal rate (irregular_sampling.h).
#include "core/mocap/irregular_sampling.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace motion {
namespace {

void check_times(const std::vector<double>& times, int64_t frames) {
  if (static_cast<int64_t>(times.size()) != frames) {
    throw std::invalid_argument("timestamps_s: " + std::to_string(times.size()) + " times for " +
                                std::to_string(frames) + " frames (one per frame)");
  }
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i])) throw std::invalid_argument("timestamps_s[" + std::to_string(i) + "]: not finite");
    if (i > 0 && !(times[i] > times[i - 1])) {
      throw std::invalid_argument("timestamps_s[" + std::to_string(i) + "]: not after timestamps_s[" +
                                  std::to_string(i - 1) + "] (times must increase)");
    }
  }
}

}  // namespace

Trial resample_to_nominal_rate(const Trial& trial, const std::vector<double>& times,
                               const IrregularSamplingOptions& options) {
  check_times(times, trial.frames);
  const double rate = trial.frame_rate_hz;
  if (!(rate > 0) || !std::isfinite(rate)) throw std::invalid_argument("frame_rate_hz: must be > 0");
  const double span = times.empty() ? 0 : times.back() - times.front();
  const double wanted = std::floor(span * rate + 1e-9) + 1;
  if (!(wanted <= static_cast<double>(options.max_frames))) {
    throw std::invalid_argument("timestamps_s: " + std::to_string(span) + " s at " + std::to_string(rate) +
                                " Hz would be more than " + std::to_string(options.max_frames) + " frames (the limit)");
  }
  const int64_t frames = trial.frames == 0 ? 0 : static_cast<int64_t>(wanted);
  Trial out = Trial::empty(trial.marker_names, frames, rate);
  out.id = trial.id;
  out.labels = trial.labels;
  const int64_t width = trial.markers() * 3;
  std::size_t i = 0;  // times[i] <= t < times[i + 1]
  for (int64_t k = 0; k < frames; ++k) {
    const double t = times.front() + static_cast<double>(k) / rate;
    while (i + 1 < times.size() && times[i + 1] <= t) ++i;
    const double* a = &trial.positions[i * static_cast<std::size_t>(width)];
    double* o = &out.positions[static_cast<std::size_t>(k * width)];
    if (i + 1 == times.size() || t == times[i]) {
      std::copy(a, a + width, o);
      continue;
    }
    if (times[i + 1] - times[i] > options.max_gap_s) continue;  // dropped frames: a gap
    const double* b = a + width;
    const double u = (t - times[i]) / (times[i + 1] - times[i]);
    for (int64_t c = 0; c < width; ++c) o[c] = a[c] + u * (b[c] - a[c]);
  }
  return out;
}

}  // namespace motion
