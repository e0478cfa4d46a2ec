// Fixed-length sequences from a trial's motion window: the classifier's
// "every 12th frame from the centre" (report chapter 5.2) and the
// synthesiser's "32 frames evenly over the whole movement" (chapter 6).
//
// Both work in time, not in frame indices: a sequence is the trial evaluated
// at a list of sample times, by linear interpolation between the two frames
// around each time (frame f is at f / rate). A time before the first frame or
// after the last one takes the first / last frame (held). A sample is NaN when
// one of the frames it interpolates is a gap; fill gaps first (gap_filling.h).
// Captures at other rates than the study's 119.88 Hz therefore give the same
// sequence for the same motion.
//
// Classification (5.2): 32 samples with a step of 12 / 119.88 s (~0.1001 s,
// every 12th frame of the study's capture), centred on the window's centre
// c = (start + end) / 2: t_i = c + (i - 15.5) * step, i = 0..31, spanning
// 31 steps = ~3.10 s. A window longer than that is seen only in its central
// 3.1 s. A window shorter than that is still centred: the samples run on into
// the still phases before and after the carry, and past the trial's ends they
// hold the first / last frame. (The study does not say what it did for short
// motions; this keeps the carry centred and the time scale fixed, which is
// what the classifier's 1-D convolutions assume.)
//
// Synthesis (6): 32 samples spread evenly over the window,
// t_i = start + i * (end - start) / 31, so the whole carry is summarised; the
// duration end - start (seconds) is returned with them because the speed of
// the motion is otherwise lost (the "pinching" of chapter 6).
//
// Sampled sequences are Trials again (same markers, labels and id; the rate is
// 1 / step, or 31 / duration for synthesis) so augmentation can run on them;
// to_feature_matrix turns one into the models' T x 48 matrix.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/mocap/preprocessing/motion_window.h"
#include "core/mocap/trial.h"

namespace motion {

inline constexpr double kStudyFrameRateHz = 119.88;
inline constexpr int64_t kStudySequenceFrames = 32;
inline constexpr int64_t kStudyFrameStep = 12;
inline constexpr double kClassificationStepS = static_cast<double>(kStudyFrameStep) / kStudyFrameRateHz;

// T x 48 (or T x 3M) float32, row-major: row t is a frame, column 3*m + a.
using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct ClassificationSampling {
  int64_t frames = kStudySequenceFrames;
  double step_s = kClassificationStepS;
};

// t_i = centre + (i - (frames - 1) / 2) * step_s.
std::vector<double> classification_sample_times(const MotionWindow& window, const ClassificationSampling& options = {});
// t_i = start + i * (end - start) / (frames - 1) (all at start when frames == 1).
std::vector<double> synthesis_sample_times(const MotionWindow& window, int64_t frames = kStudySequenceFrames);

// The trial at the given times (linear interpolation, ends held, NaN through
// gaps). The result's frame rate is `rate_hz`.
Trial sample_at_times(const Trial& trial, const std::vector<double>& times_s, double rate_hz);

// The classifier's sequence (rate 1 / step_s).
Trial sample_classification(const Trial& trial, const MotionWindow& window, const ClassificationSampling& options = {});

struct SynthesisSample {
  Trial sequence;     // `frames` samples; rate (frames - 1) / duration_s (or the trial's rate for an instant)
  double duration_s;  // end - start of the window
};
SynthesisSample sample_synthesis(const Trial& trial, const MotionWindow& window, int64_t frames = kStudySequenceFrames);

// frames x 48 in canonical marker order (columns found by name, so any column
// order works); throws std::invalid_argument naming a canonical marker the
// trial lacks. NaN stays NaN.
FeatureMatrix to_feature_matrix(const Trial& sequence);
// The inverse: a canonical 16-marker trial from a T x 48 matrix.
Trial from_feature_matrix(const FeatureMatrix& features, double rate_hz, std::string id = {});

}  // namespace motion
