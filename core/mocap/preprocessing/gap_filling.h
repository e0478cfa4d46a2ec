// Gap filling and rejection of incomplete trials (report chapter 4.1 and 5.2,
// ../shared/spec/markers.md "Coordinates and rates").
//
// Real captures have short gaps (occluded samples, NaN); the study dropped the
// 53 of 858 trials whose C7 marker was missing entirely. This file does both
// parts of that clean-up:
//
// fill_gaps: every run of missing samples of a marker (a sample is missing
// when any of its three coordinates is not finite) whose length, in seconds
// (missing frames / frame rate), is at most max_gap_s is filled:
//   - interior gaps, kLinear: straight line between the two bracketing present
//     samples;
//   - interior gaps, kCubic (the default, like Vicon Nexus' spline fill): the
//     cubic polynomial in time through the two present samples on each side of
//     the gap (a-1, a, b, b+1); when a-1 or b+1 is not an original present
//     sample it drops to the quadratic or the line through what is there. It
//     reproduces polynomial motion up to degree 3 exactly;
//   - leading / trailing gaps (before the first or after the last present
//     sample): the nearest present sample is held, when fill_edges is on.
// Longer gaps are left untouched (NaN) and counted in the report: a gap is
// filled completely or not at all. Filling uses only original samples, so the
// result does not depend on the order in which gaps are visited.
//
// require_markers: a trial that lacks a column for a required marker, or whose
// column has no present sample at all, is rejected with RejectedTrial naming
// the trial id and the marker. The default requirement is the canonical 16
// markers (every model input needs all 48 features; C7 is the one the study
// actually lost).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/trial.h"

namespace motion {

enum class GapMethod { kLinear, kCubic };

struct GapFillOptions {
  double max_gap_s = 0.20;  // longest gap filled, seconds (24 frames at 119.88 Hz)
  GapMethod method = GapMethod::kCubic;
  bool fill_edges = true;  // hold the nearest sample over leading/trailing gaps up to max_gap_s
};

struct MarkerGapReport {
  std::string marker;
  int64_t missing = 0;  // missing samples before filling
  int64_t filled = 0;   // of which filled
  int64_t gaps = 0;     // runs of missing samples before filling
  int64_t unfilled_gaps = 0;
  int64_t longest_unfilled_frames = 0;
};

struct GapFillReport {
  std::vector<MarkerGapReport> markers;  // one per marker column, in column order
  int64_t filled() const;
  int64_t unfilled() const;  // missing samples left
};

// Fills the short gaps of every marker in place.
GapFillReport fill_gaps(Trial& trial, const GapFillOptions& options = {});
// Fills the short gaps of one marker column in place.
MarkerGapReport fill_marker_gaps(Trial& trial, int64_t marker, const GapFillOptions& options = {});

// A trial that cannot be used because a required marker is missing entirely.
class RejectedTrial : public std::runtime_error {
 public:
  RejectedTrial(std::string trial_id, std::string marker, const std::string& reason);
  const std::string& trial_id() const { return trial_id_; }
  const std::string& marker() const { return marker_; }

 private:
  std::string trial_id_;
  std::string marker_;
};

// The canonical marker names (kMarkerNames) as strings.
std::vector<std::string> canonical_marker_names();

// Throws RejectedTrial for the first required marker (in the given order) that
// has no column or no present sample.
void require_markers(const Trial& trial, const std::vector<std::string>& required = canonical_marker_names());

struct Rejection {
  std::string trial_id;
  std::string marker;
  std::string reason;  // the RejectedTrial message
};

// Keeps the trials that pass require_markers (in order) and, when `rejected`
// is given, appends one Rejection per dropped trial.
std::vector<Trial> drop_incomplete_trials(std::vector<Trial> trials,
                                          const std::vector<std::string>& required = canonical_marker_names(),
                                          std::vector<Rejection>* rejected = nullptr);

}  // namespace motion
