// Irregular sample times to the nominal rate (irregular_sampling.h): the
// stream resampler's frames for the whole sequence pushed at once.
#include "core/mocap/preprocessing/irregular_sampling.h"

#include "core/mocap/preprocessing/stream_resampler.h"

namespace motion {

Trial resample_to_nominal_rate(const Trial& trial, const std::vector<double>& times,
                               const IrregularSamplingOptions& options) {
  StreamResampler resampler(trial.marker_names, trial.frame_rate_hz, options);
  Trial out = resampler.push(trial, times);
  out.id = trial.id;
  out.labels = trial.labels;
  return out;
}

}  // namespace motion
