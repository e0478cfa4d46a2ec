// From a raw trial (any marker names, length and rate) to the classifier's
// 32 x 48 input, as the study prepared its data (chapter 5.2):
//   1. map marker names onto the canonical 16 (subject prefixes, aliases);
//   2. require every canonical marker to be present somewhere (RejectedTrial
//      names the trial and the marker; the study dropped trials without C7);
//   3. remove marker spikes (swaps, ghost samples: sample_spikes.h), then
//      interpolate short gaps;
//   4. find the motion window from the bowl's speed;
//   5. sample 32 frames about 0.1 s apart centred on the window (in time, so
//      any frame rate gives the same result; a window shorter than 3.2 s
//      extends into the still phases, see sampling.h).
// The settings are stored in the model's checkpoint so the server applies
// exactly what the model was trained with. `point_set` says what the model
// was trained on: skin markers, or a body tracker's joints read through their
// virtual markers (point_sets.h); the server picks a model by the point set of
// the sequence it classifies.
#pragma once

#include <map>
#include <string>

#include "core/mocap/naming/marker_mapping.h"
#include "core/mocap/naming/point_sets.h"
#include "core/mocap/preprocessing/gap_filling.h"
#include "core/mocap/preprocessing/motion_window.h"
#include "core/mocap/preprocessing/sample_spikes.h"
#include "core/mocap/preprocessing/sampling.h"
#include "core/mocap/trial.h"

namespace motion {

struct ClassificationPreprocessing {
  SpikeOptions spikes;
  GapFillOptions gaps;
  MotionWindowOptions window;
  ClassificationSampling sampling;
  PointSet point_set = PointSet::kMarkers;

  void write_metadata(std::map<std::string, std::string>& metadata) const;  // keys "preprocessing.*"
  // Missing keys keep their defaults; malformed values throw std::invalid_argument naming the key.
  static ClassificationPreprocessing from_metadata(const std::map<std::string, std::string>& metadata);
};

struct PreparedSequence {
  Trial canonical;         // the whole trial on the canonical markers, gaps filled
  MotionWindow window;     // where the carry is
  Trial sampled;           // the 32 sampled frames (canonical markers, metres)
  FeatureMatrix features;  // sampled as 32 x 48
};

// Throws RejectedTrial (marker missing, or a gap left in the sampled frames),
// NoMotionError (the bowl never moves) or std::invalid_argument.
PreparedSequence prepare_for_classification(const Trial& raw, const ClassificationPreprocessing& preprocessing,
                                            const MarkerAliases& aliases = {});

// An already-sampled window (frames x canonical markers) as features; throws
// std::invalid_argument unless it has exactly `frames` frames and no gaps.
FeatureMatrix sampled_window_features(const Trial& window, int64_t frames);

}  // namespace motion
