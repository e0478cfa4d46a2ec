// libFuzzer: the path from a serialized ClassifyRequest to the prepared
// tensor, as motiond's Classify runs it: the wire checks of server/convert.h
// (a tracker's point set turned into the canonical markers, timestamps_s
// resampled to the nominal rate, the request's marker aliases), then the study preprocessing (marker mapping, spikes,
// gaps, motion window, sampling) to the 32 x 48 features. A client's bad input must surface as one of the errors the
// service answers as the client's (RequestError, InvalidTrial, RejectedTrial, NoMotionError); anything else escaping is
// an internal error a client could trigger, and features that are not finite from bounded input are a finding too.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/classify/classification_preprocessing.h"
#include "core/mocap/invalid_trial.h"
#include "core/mocap/naming/markers.h"
#include "core/mocap/preprocessing/gap_filling.h"
#include "core/mocap/preprocessing/motion_window.h"
#include "fuzz/trial_invariants.h"
#include "server/convert.h"
#include "server/request_error.h"

namespace {

void prepare(const motion::v1::Sequence& s, bool window, const motion::server::Limits& limits,
             const motion::MarkerAliases& aliases) {
  const motion::ClassificationPreprocessing preprocessing;
  motion::FeatureMatrix features;
  if (window) {
    const int64_t frames = preprocessing.sampling.frames;
    features = motion::sampled_window_features(motion::server::to_sampled_window(s, "s", limits, frames), frames);
  } else {
    const motion::server::RawInput in = motion::server::to_raw_input(s, "s", limits, aliases);
    features = motion::prepare_for_classification(in.trial, preprocessing, in.aliases).features;
  }
  motion::fuzz::require(features.rows() == preprocessing.sampling.frames && features.cols() == 48);
  for (Eigen::Index i = 0; i < features.size(); ++i) motion::fuzz::require(std::isfinite(features.data()[i]));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  motion::v1::ClassifyRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;
  motion::server::Limits limits;
  limits.max_frames = 20000;  // keeps one execution short; the checks are the same
  const bool window = request.input_kind() == motion::v1::INPUT_KIND_SAMPLED_WINDOW;
  // motiond overlays the request's aliases on its own table and refuses a bad
  // one (INVALID_ARGUMENT) before any sequence is read.
  motion::MarkerAliases aliases;
  try {
    aliases = motion::server::overlay_marker_aliases({}, request.marker_aliases());
  } catch (const motion::server::RequestError&) {
    return 0;
  }
  for (int i = 0; i < request.sequences_size() && i < 4; ++i) {
    try {
      prepare(request.sequences(i), window, limits, aliases);
    } catch (const motion::server::RequestError&) {
    } catch (const motion::InvalidTrial&) {
    } catch (const motion::RejectedTrial&) {
    } catch (const motion::NoMotionError&) {
    }
  }
  return 0;
}
