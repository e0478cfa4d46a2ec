// Irregular sample times to the nominal rate, for a stream: samples come in
// chunks, and each push returns the nominal-rate frames that are due, the
// same frames the whole sequence gives at once (resample_to_nominal_rate,
// irregular_sampling.h, is one push). Frame k is at
// t0 + k / rate, t0 the first sample's time; a frame between two samples
// further apart than max_gap_s is a gap (NaN). The last sample is kept, so
// frames between chunks are interpolated across them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/mocap/preprocessing/irregular_sampling.h"
#include "core/mocap/trial.h"

namespace motion {

class StreamResampler {
 public:
  // options.max_frames bounds the frames of one push. Throws
  // std::invalid_argument for a rate that is not positive and finite.
  StreamResampler(std::vector<std::string> names, double rate_hz, const IrregularSamplingOptions& options = {});

  // `samples` (the constructor's names) at `times_s`, one per frame, finite
  // and increasing, after every earlier push's. Throws std::invalid_argument
  // naming "timestamps_s[i]" (i + index_offset) for a bad time or for a jump
  // that would be more than options.max_frames frames; the resampler is
  // then unchanged.
  Trial push(const Trial& samples, const std::vector<double>& times_s, int64_t index_offset = 0);

 private:
  void check(const std::vector<double>& times_s, int64_t frames, int64_t index_offset) const;

  std::vector<std::string> names_;
  double rate_, max_gap_s_;
  int64_t max_frames_;
  bool started_ = false;
  double t0_ = 0, last_t_ = 0;
  int64_t next_frame_ = 0;
  std::vector<double> last_;  // the last sample's coordinates
};

}  // namespace motion
