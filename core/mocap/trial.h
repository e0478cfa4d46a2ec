// A motion-capture trial in memory: frames x markers x 3 positions in metres
// (NaN = gap, an occluded sample), its frame rate, the marker names of its
// columns and, for trials of a dataset, the study's labels
// (../shared/spec/markers.md, "Labels of a trial").
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace motion {

// The study's conditions of one trial. Empty strings mean "not labelled"
// (a raw capture); dataset loaders validate them against label_vocabulary.h.
struct TrialLabels {
  std::string participant;  // P01 ... P13 (any id for user data)
  std::string size;         // S M L XL
  std::string weight;       // heavy heavier heaviest
  std::string balance;      // balanced unbalanced
  std::string orientation;  // facing left right
  std::string strategy;     // A ... I

  bool operator==(const TrialLabels&) const = default;
};

struct Trial {
  std::string id;                         // trial id (manifest trial_id, or the file stem)
  double frame_rate_hz = 0;               // > 0
  std::vector<std::string> marker_names;  // one per marker column, no subject prefix
  int64_t frames = 0;
  // frame-major: positions[(f * markers() + m) * 3 + a], metres, NaN = gap.
  std::vector<double> positions;
  TrialLabels labels;
  // Empty: frame f was recorded at f / frame_rate_hz. Else one per frame, the
  // time of its recording in seconds (a tracker's actual frame times),
  // strictly increasing; frame_rate_hz is then the nominal rate.
  std::vector<double> timestamps_s;

  int64_t markers() const { return static_cast<int64_t>(marker_names.size()); }
  double& at(int64_t frame, int64_t marker, int axis) {
    return positions[static_cast<std::size_t>((frame * markers() + marker) * 3 + axis)];
  }
  double at(int64_t frame, int64_t marker, int axis) const {
    return positions[static_cast<std::size_t>((frame * markers() + marker) * 3 + axis)];
  }
  // A sample is present when all three coordinates are finite.
  bool present(int64_t frame, int64_t marker) const {
    return std::isfinite(at(frame, marker, 0)) && std::isfinite(at(frame, marker, 1)) &&
           std::isfinite(at(frame, marker, 2));
  }
  // Column of a marker by name, or -1.
  int64_t marker_index(const std::string& name) const {
    for (std::size_t i = 0; i < marker_names.size(); ++i)
      if (marker_names[i] == name) return static_cast<int64_t>(i);
    return -1;
  }
  // Column of a marker the caller needs; throws std::invalid_argument
  // ("trial '<id>' has no marker <name>") when there is none.
  int64_t required_marker_index(const std::string& name) const {
    const int64_t m = marker_index(name);
    if (m < 0) throw std::invalid_argument("trial '" + id + "' has no marker " + name);
    return m;
  }
  double duration_s() const { return frame_rate_hz > 0 ? static_cast<double>(frames) / frame_rate_hz : 0.0; }

  // An all-gap trial of the given size.
  static Trial empty(std::vector<std::string> names, int64_t frames, double rate_hz) {
    Trial t;
    t.frame_rate_hz = rate_hz;
    t.marker_names = std::move(names);
    t.frames = frames;
    t.positions.assign(static_cast<std::size_t>(frames * t.markers() * 3), std::numeric_limits<double>::quiet_NaN());
    return t;
  }
};

}  // namespace motion
