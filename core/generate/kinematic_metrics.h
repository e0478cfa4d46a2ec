// Motion figures read off the markers themselves, with no learned network:
// a second feature space for FID (so a weak recognizer cannot hide a bad
// generator), and what weight does to the body.
//
// Kinematic features of one motion (32 frames over its duration, metres), 26
// values: for each of LHND, RHND, BOWL, the pelvis centre (mean of the 4
// waist markers) and the head centre (mean of the 4 head markers) the mean
// and the largest speed over the frame steps (m/s); the mean height of both
// hands, the bowl and the head centre, the bowl's lowest and highest height;
// the mean hand-to-hand distance, each hand's mean distance to the bowl, the
// bowl's mean horizontal distance from the pelvis centre; the mean trunk
// flexion (conditional_claims.h, in radians); the duration (s); the mean and
// the largest speed of each toe (LTOE, RTOE), so feet that stay put while the
// body travels stand out. Each feature
// is z-scored with the real training motions' statistics before FID, so
// metres, seconds and radians weigh alike.
//
// Weight through the body, per weight label: the mean transport tempo (the
// bowl's horizontal path length over the motion's duration, m/s) and the
// mean trunk flexion (degrees). A weight's effect is the last weight label's
// mean minus the first's (heaviest minus heavy in the study's schema), with
// its standard error from the two labels' spreads, sqrt(s1^2/n1 + s2^2/n2),
// the motions taken as independent. Real motions of one person are not, so
// for them it is a lower bound: an effect within two of these errors of zero
// has a sign the motions do not tell.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "core/mocap/preprocessing/sampling.h"

namespace motion {

inline constexpr int kKinematicFeatures = 26;
// The features' names, in order (e.g. "LHND mean speed").
const std::array<const char*, kKinematicFeatures>& kinematic_feature_names();

struct TimedMotion {
  FeatureMatrix features;  // frames x 48, metres
  double duration_s = 0;
  std::string weight;  // its weight label
};

// Throws std::invalid_argument for fewer than 2 frames or a duration that is not positive.
Eigen::VectorXd kinematic_features(const FeatureMatrix& motion, double duration_s);

// FID in the kinematic space: generated against the real training motions,
// and size-matched (the first reference.size() generated motions, and the
// held-out real ones, each against `reference`, a same-size draw of real
// training motions). NaN where a set has fewer than 2 motions.
// mean_gap_sd: per feature, the generated motions' mean minus the real
// training motions', in the training motions' standard deviations (what
// drives fid_train).
struct KinematicFid {
  double fid_train = 0, fid_matched = 0, fid_matched_floor = 0;
  std::vector<double> mean_gap_sd;
};
KinematicFid kinematic_fid(const std::vector<TimedMotion>& generated, const std::vector<TimedMotion>& train,
                           const std::vector<TimedMotion>& held_out, const std::vector<TimedMotion>& reference);

// Stepping: a person who carries the bowl farther than they reach walks, and
// the feet travel with the body. Over the motions whose pelvis centre (the
// 4 waist markers) travels more than kSteppingPelvisTravel horizontally from
// the first frame to the last, toe_over_pelvis is the median of the toes'
// mean horizontal travel (LTOE, RTOE, first to last frame) over the pelvis's:
// about 1 for walking, about 0 for feet that stay while the body slides
// (NaN without such motions). leg_p99_m: over every motion, the 99th
// percentile of its largest distance from the pelvis centre to a toe.
inline constexpr double kSteppingPelvisTravel = 0.5;  // metres
struct Stepping {
  int64_t motions = 0;  // those whose pelvis travels more than kSteppingPelvisTravel
  double toe_over_pelvis = 0, leg_p99_m = 0;
};
Stepping stepping(const std::vector<TimedMotion>& motions);

struct WeightEffects {
  std::map<std::string, double> tempo_mps, flexion_deg;       // per weight label
  double tempo_effect_mps = 0, flexion_effect_deg = 0;        // last label minus first
  double tempo_effect_se_mps = 0, flexion_effect_se_deg = 0;  // their standard errors
};
// `weights`: the labels in order (the schema's). NaN effects when either end has no motion,
// NaN errors when either has fewer than two.
WeightEffects weight_effects(const std::vector<TimedMotion>& motions, const std::vector<std::string>& weights);

}  // namespace motion
