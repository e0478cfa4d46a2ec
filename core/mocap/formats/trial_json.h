// A trial as one JSON object, the format `motionctl generate --format json`
// writes (one motion per file):
//   {"frame_rate_hz": 31.0, "frames": 32, "marker_names": ["LFHD", ...],
//    "positions": [x, y, z, ...],   frame-major, metres, null = gap (NaN)
//    "labels": {"weight": "heavy", ...},   the trial's non-empty labels
//    "duration_s": 2.1, "seed": 7, "index": 0, "model": "generator-cond", "version": 1}
// positions[(f * markers + m) * 3 + a] as in Trial. duration_s is always
// written (the trial's duration unless the extras give one); seed, index,
// model and version only when given. Numbers are written in the shortest form
// that reads back as the same double, so a trial round-trips bit for bit.
//
// The reader needs frame_rate_hz (finite, > 0), frames (integer, 1 ..
// kMaxMocapFrames), marker_names (1 .. kMaxMocapMarkers non-empty, unique
// strings; a subject prefix "P01:LFHD" is stripped as by the other readers)
// and positions (exactly frames x markers x 3 numbers or nulls). labels is
// optional: an object of strings, the keys participant, size, weight,
// balance, orientation, strategy (others are ignored; no vocabulary check,
// as for raw CSV and C3D trials). The optional extras must have their types
// when present (duration_s a finite number >= 0, seed an unsigned integer,
// index and version integers, model a string). Other keys are ignored.
// Malformed input throws MocapFormatError naming the source, the byte offset
// for a JSON syntax error, and the field otherwise; a failure never returns a
// partial trial.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/mocap/format_error.h"
#include "core/mocap/trial.h"

namespace motion {

// The fields of a trial JSON file beyond the trial: the provenance of a
// generated motion.
struct TrialJsonExtras {
  std::optional<double> duration_s;  // written as trial.duration_s() when absent
  std::optional<uint64_t> seed;
  std::optional<int64_t> index;
  std::optional<std::string> model;
  std::optional<int64_t> version;

  bool operator==(const TrialJsonExtras&) const = default;
};

struct TrialJson {
  Trial trial;
  TrialJsonExtras extras;
};

// `source` names the input in error messages (usually the path). id is left empty.
TrialJson read_trial_json(std::string_view text, const std::string& source);
TrialJson read_trial_json_file(const std::string& path);  // id = file stem; unreadable file: MocapFormatError

// Throws std::invalid_argument for a trial check_trial_for_writing rejects or
// a non-finite / negative duration_s.
std::string write_trial_json(const Trial& trial, const TrialJsonExtras& extras = {});
// Atomic: temporary file in the same folder, fsync, rename.
void write_trial_json_file(const std::string& path, const Trial& trial, const TrialJsonExtras& extras = {});

// Sets the TrialLabels field named `key` (participant, size, weight, balance,
// orientation, strategy); false for any other key.
bool set_trial_label(TrialLabels& labels, std::string_view key, std::string value);

}  // namespace motion
