#include "core/mocap/preprocessing/sample_spikes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace motion {
namespace {

double distance(const Trial& t, int64_t f, int64_t g, int64_t m) {
  double s = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = t.at(f, m, a) - t.at(g, m, a);
    s += d * d;
  }
  return std::sqrt(s);
}

// The first present sample after f within `limit` frames, or -1.
int64_t next_present(const Trial& t, int64_t m, int64_t f, int64_t limit) {
  for (int64_t g = f + 1; g < t.frames && g <= f + limit; ++g)
    if (t.present(g, m)) return g;
  return -1;
}

}  // namespace

SpikeReport remove_marker_spikes(Trial& trial, int64_t marker, const SpikeOptions& options) {
  SpikeReport report;
  if (!options.enabled) return report;
  const double dt = 1.0 / trial.frame_rate_hz;
  // At most 2^40 frames, so no rate can overflow the conversion.
  const auto max_run = std::max<int64_t>(1, std::llround(std::min(options.max_spike_s * trial.frame_rate_hz, 0x1p40)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto limit = [&](int64_t frames) { return options.max_speed_mps * dt * static_cast<double>(frames); };
  int64_t last = -1;  // last trusted present sample
  for (int64_t f = 0; f < trial.frames; ++f) {
    if (!trial.present(f, marker)) continue;
    if (last < 0 || distance(trial, f, last, marker) <= limit(f - last)) {
      last = f;
      continue;
    }
    // A jump at f: look for the jump back, to near `last`, within max_run frames.
    int64_t back = -1;
    for (int64_t prev = f, g = next_present(trial, marker, f, max_run); g >= 0 && g - f <= max_run;
         prev = g, g = next_present(trial, marker, g, max_run)) {
      const bool jumps = distance(trial, g, prev, marker) > limit(g - prev);
      if (jumps && distance(trial, g, last, marker) <= limit(g - last)) {
        back = g;
        break;
      }
    }
    if (back < 0) {
      last = f;  // no return: the marker moved, trust it from here
      continue;
    }
    for (int64_t s = f; s < back; ++s) {
      if (!trial.present(s, marker)) continue;
      for (int a = 0; a < 3; ++a) trial.at(s, marker, a) = nan;
      ++report.samples;
    }
    ++report.spikes;
    last = back;
    f = back;
  }
  return report;
}

SpikeReport remove_spikes(Trial& trial, const SpikeOptions& options) {
  if (!(trial.frame_rate_hz > 0) || !std::isfinite(trial.frame_rate_hz))
    throw std::invalid_argument("remove_spikes: frame rate must be > 0");
  if (!(options.max_speed_mps > 0) || !(options.max_spike_s > 0))
    throw std::invalid_argument("remove_spikes: max_speed_mps and max_spike_s must be > 0");
  SpikeReport total;
  for (int64_t m = 0; m < trial.markers(); ++m) {
    const SpikeReport r = remove_marker_spikes(trial, m, options);
    total.spikes += r.spikes;
    total.samples += r.samples;
  }
  return total;
}

}  // namespace motion
