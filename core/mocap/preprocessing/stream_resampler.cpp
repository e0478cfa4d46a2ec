#include "core/mocap/preprocessing/stream_resampler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace motion {
namespace {

constexpr double kFrameEpsilon = 1e-9;  // as resample_to_nominal_rate's frame count

}  // namespace

StreamResampler::StreamResampler(std::vector<std::string> names, double rate_hz,
                                 const IrregularSamplingOptions& options)
    : names_(std::move(names)), rate_(rate_hz), max_gap_s_(options.max_gap_s), max_frames_(options.max_frames) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("frame_rate_hz: must be > 0");
}

void StreamResampler::check(const std::vector<double>& times, int64_t frames, int64_t offset) const {
  const auto at = [offset](std::size_t i) {
    return "timestamps_s[" + std::to_string(offset + static_cast<int64_t>(i)) + "]";
  };
  if (static_cast<int64_t>(times.size()) != frames) {
    throw std::invalid_argument("timestamps_s: " + std::to_string(times.size()) + " times for " +
                                std::to_string(frames) + " frames (one per frame)");
  }
  double previous = last_t_;
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i])) throw std::invalid_argument(at(i) + ": not finite");
    if ((started_ || i > 0) && !(times[i] > previous)) {
      throw std::invalid_argument(at(i) + ": not after " + (i > 0 ? at(i - 1) : "the previous chunk's last time") +
                                  " (times must increase)");
    }
    previous = times[i];
  }
  if (times.empty()) return;
  const double t0 = started_ ? t0_ : times.front();
  const double due = std::floor((times.back() - t0) * rate_ + kFrameEpsilon) + 1 - static_cast<double>(next_frame_);
  if (!(due <= static_cast<double>(max_frames_))) {
    throw std::invalid_argument("timestamps_s: " + std::to_string(times.back() - t0) + " s at " +
                                std::to_string(rate_) + " Hz would be more than " + std::to_string(max_frames_) +
                                " frames (the limit)");
  }
}

Trial StreamResampler::push(const Trial& samples, const std::vector<double>& times, int64_t index_offset) {
  check(times, samples.frames, index_offset);
  const auto width = static_cast<std::size_t>(samples.markers() * 3);
  std::vector<double> out;
  int64_t frames = 0;
  for (std::size_t j = 0; j < times.size(); ++j) {
    const double* b = &samples.positions[j * width];
    if (!started_) {
      started_ = true;
      t0_ = last_t_ = times[j];
      last_.assign(b, b + width);
    }
    for (;; ++next_frame_) {
      const double t = t0_ + static_cast<double>(next_frame_) / rate_;
      if (t > times[j] + kFrameEpsilon / rate_) break;
      ++frames;
      const std::size_t o = out.size();
      out.resize(o + width, std::numeric_limits<double>::quiet_NaN());
      if (t >= times[j]) {
        std::copy(b, b + width, out.begin() + static_cast<std::ptrdiff_t>(o));
      } else if (t == last_t_) {
        std::copy(last_.begin(), last_.end(), out.begin() + static_cast<std::ptrdiff_t>(o));
      } else if (times[j] - last_t_ <= max_gap_s_) {
        const double u = (t - last_t_) / (times[j] - last_t_);
        for (std::size_t c = 0; c < width; ++c) out[o + c] = last_[c] + u * (b[c] - last_[c]);
      }
    }
    last_t_ = times[j];
    last_.assign(b, b + width);
  }
  Trial t = Trial::empty(names_, frames, rate_);
  t.id = samples.id;
  t.positions = std::move(out);
  return t;
}

}  // namespace motion
