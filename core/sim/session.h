// A participant's session: their simulated trials one after the other as one
// continuous recording, for testing online carry detection.
//
// Between two trials the person idles, steps back from the table and returns
// (a bridge of idle_before_s + walk_s + idle_after_s, the idle times drawn
// uniformly from their ranges) while the bowl stays where it was put down.
// Each trial is turned about the vertical through its bowl's first sample so
// that it carries the bowl back the way the previous trial came, and
// translated in x and y so that its bowl starts exactly where the previous
// trial's bowl ended: the carries go to and fro between two places near the
// study's tables instead of drifting across the lab (the study's
// augmentation turns trials about the same pivot, so the classifiers know
// such motions). The bridge moves the body from the last pose of one trial to
// the first pose of the next: its root (the pelvis centre) along a curve
// that reaches walk_back_m behind the body, its heading (pelvis orientation
// about z) and its posture (the markers relative to root and heading) eased
// with a smoothstep. The bowl's height, if the tables differ, is eased over
// the whole bridge. Bridge samples get the simulator's marker noise.
//
// The carries: each trial's motion window (motion_window.h), offset to the
// session's frames; start_s = first_frame / rate and end_s = last_frame /
// rate, with the trial's labels. Trials whose window cannot be found are in
// the recording but not in the carry list (none in the default corpus).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mocap/trial.h"
#include "core/sim/corpus.h"

namespace motion::sim {

struct SessionOptions {
  double idle_before_min_s = 0.8, idle_before_max_s = 2.0;
  double walk_s = 2.5;
  double walk_back_m = 1.0;
  double idle_after_min_s = 0.8, idle_after_max_s = 2.0;
  double noise_m = 0.001;
  uint64_t seed = 1;
  std::size_t trials_per_session = 0;  // 0: every trial of the participant
};

struct SessionCarry {
  std::string trial_id;
  TrialLabels labels;
  int64_t first_frame = 0;  // inclusive, session frames
  int64_t last_frame = 0;   // inclusive
  double start_s = 0;
  double end_s = 0;
};

// Where join_trials put a trial: turned by `turn` (radians) about the vertical
// through `pivot`, then moved by `shift` (horizontal), after a bridge of
// idle_before + walk + idle_after frames (none before the first trial).
struct TrialPlacement {
  double turn = 0;
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  int64_t idle_before = 0, walk = 0, idle_after = 0;
};

struct Session {
  Trial recording;  // the trials' points and rate; id "<participant>_session"
  std::vector<SessionCarry> carries;
  std::vector<TrialPlacement> placements;  // one per trial
};

// Joins trials (same rate, same markers) with bridges. Throws std::invalid_argument for none or mixed trials.
Session join_trials(const std::vector<Trial>& trials, const SessionOptions& options = {});

// Joins other recordings of the same trials (the same frame counts and rate,
// other points, e.g. a tracker's exact joints) as `like` joined its trials:
// the same turns, shifts and bridge lengths. The bridges move the body as
// join_trials' do (its root from the hip joints when there are no pelvis
// markers), without noise, and ease the bowl to where the next trial picks it
// up. Throws std::invalid_argument when the trials do not match the placements.
Trial join_like(const std::vector<Trial>& trials, const Session& like, const SessionOptions& options = {});

// The session of one participant (index into plan.participants) from their
// trials in design order; with a tracker's point set in plan.config.tracker,
// as that tracker sees it (tracker_session.h).
Session simulate_session(const CorpusPlan& plan, int participant, const SessionOptions& options = {});

// Writes <dir>/<participant>_session.csv (Vicon CSV, millimetres; a tracker's
// with its frame times, vicon_csv.h) and <dir>/<participant>_session.carries.csv
// for every participant of the configuration. The carries file has the header
//   carry,trial_id,start_s,end_s,first_frame,last_frame,participant,size,weight,balance,orientation,strategy
// and one row per carry (times with 4 decimals, frames 0-based in the session).
void write_sessions(const std::string& dir, const SimulatorConfig& config, const SessionOptions& options = {},
                    const CorpusProgress& progress = {});

}  // namespace motion::sim
