// A simulated trial as a body tracker records it: the joint centres of
// tracker_joints.h sampled at the tracker's rate, with the errors of a
// markerless tracker. Each effect has its option (0 turns it off):
//
//   rate_hz                 frames per second (Kinect v2 streams bodies at 30 Hz;
//                           phone pose estimators at 15-30)
//   noise_m                 sd per coordinate of a joint seen at reference_distance_m
//                           from the camera; it grows by noise_growth_per_m (a
//                           fraction per metre) beyond it, and occluded joints (behind
//                           the torso or the bowl as the camera sees them) get
//                           occluded_noise_factor times it; capped at max_noise_m
//   jitter_s                sd of each frame's sampling time around its nominal time
//                           (the trial's timestamps_s: each frame's actual time, strictly
//                           increasing; read at the nominal times the jitter shows as
//                           motion-dependent error)
//   drop_fraction           share of frames the tracker delivers no body in (all gaps)
//   swap_rate_hz            left/right confusions per second, each 0.1-0.4 s long
//                           (the whole body's left and right points exchanged)
//   lost_limb_rate_hz       limbs lost per second, each 0.2-1.0 s: one arm's or one
//                           leg's distal points are gaps
//   bowl_noise_m            sd per coordinate of the object detector's bowl centre
//   bowl_drop_fraction      share of frames without a bowl detection
//
// The camera stands camera_distance_m in front of the participant's start
// position (facing them as they first stand), its lens camera_height_m above
// the floor. The defaults sit inside the ranges of markerless trackers'
// published evaluations of Kinect v2 against optical motion capture (Wang,
// Kurillo, Ofli and Bajcsy 2015, "Evaluation of pose tracking accuracy in the
// first and second generations of Microsoft Kinect", IEEE ICHI: joint offsets
// of a few centimetres, outliers modelled apart, three viewpoints compared;
// Otte et al. 2016, PLoS ONE, PMC5115766: the largest noise at the feet and
// ankles); the exact figures are this project's choice, documented in
// docs/point-sets.md, not values taken from those papers.
#pragma once

#include "core/mocap/naming/point_sets.h"
#include "core/mocap/trial.h"
#include "core/sim/participant.h"
#include "core/sim/study_design.h"
#include "core/sim/trial_plan.h"

namespace motion::sim {

struct TrackerOptions {
  PointSet point_set = PointSet::kMarkers;  // kMarkers: skin markers, no tracker
  double rate_hz = 30;
  double noise_m = 0.015;
  double reference_distance_m = 2.0;
  double noise_growth_per_m = 0.25;
  double occluded_noise_factor = 2.0;
  double max_noise_m = 0.04;
  double jitter_s = 0.004;
  double drop_fraction = 0.05;
  double swap_rate_hz = 0.05;
  double lost_limb_rate_hz = 0.05;
  double bowl_noise_m = 0.02;
  double bowl_drop_fraction = 0.05;
  double camera_distance_m = 2.5;
  double camera_height_m = 1.0;
};

// Throws std::invalid_argument naming the option outside its range: rate 1-240 Hz,
// noise 0-0.2 m, fractions 0-0.5, rates 0-10 per second, the camera 0.5-10 m away
// and 0-3 m high.
void check_tracker_options(const TrackerOptions& options);

// The plan's trial as the tracker records it: the set's points (BOWL last) at
// floor(duration x rate_hz) + 1 frames with their actual times in
// timestamps_s, its errors drawn from the plan's noise seed. Id and labels as render_trial sets them.
Trial render_tracker_trial(const Participant& participant, const TrialCondition& condition, const TrialPlan& plan,
                           const TrackerOptions& options);

}  // namespace motion::sim
