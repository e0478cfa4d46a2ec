// Between the wire format (motion.v1.Sequence) and the engine's Trial, with
// the validation of every field. Errors are RequestError INVALID_ARGUMENT
// naming the field (`field` is its path, e.g. "sequences[3]") and the limit.
#pragma once

#include <cstdint>
#include <string>

#include "core/mocap/naming/marker_mapping.h"
#include "core/mocap/naming/point_sets.h"
#include "core/mocap/trial.h"
#include "motion/v1/motion.pb.h"
#include "server/limits.h"

namespace motion::server {

// A raw trial: any canonical markers in any order (subject prefixes
// stripped), NaN gaps allowed; a tracker's points (point_set) by their names.
Trial to_trial(const v1::Sequence& sequence, const std::string& field, const Limits& limits);

// What Classify classifies of a raw sequence: markers as they come with the
// aliases to map them by, or a tracker's joints already turned into the
// canonical 16 (point_sets.h; the aliases applied, none left); resampled to
// the nominal rate first when the sequence has timestamps_s.
struct RawInput {
  Trial trial;
  MarkerAliases aliases;
  PointSet point_set = PointSet::kMarkers;  // what the sequence came as
};
RawInput to_raw_input(const v1::Sequence& sequence, const std::string& field, const Limits& limits,
                      const MarkerAliases& aliases);

// A stream's rate and marker names (no frames) from its first chunk's
// sequence, which may hold no frames: checked as to_trial checks them.
Trial to_stream_header(const v1::Sequence& sequence, const std::string& field, const Limits& limits);

// Frames [first_frame, first_frame + max_frames) (cut at its end) of a
// stream's chunk, whose first message fixed the rate and the marker names
// (`header`: rate and names, no frames). The whole chunk is checked: frames
// (0 to the frame limit) and the count of positions; the values read, each.
Trial to_stream_chunk(const v1::Sequence& sequence, const std::string& field, const Limits& limits, const Trial& header,
                      uint64_t first_frame = 0, uint64_t max_frames = UINT64_MAX);

// An already-sampled window: exactly `frames` frames on the canonical
// markers in order (marker_names empty or canonical), no gaps.
Trial to_sampled_window(const v1::Sequence& sequence, const std::string& field, const Limits& limits, int64_t frames);

// A trial as the wire format (positions as float).
v1::Sequence to_sequence(const Trial& trial);

// The server's alias table overlaid with a request's (which wins); at most 64
// entries, every target canonical (INVALID_ARGUMENT naming `field`).
MarkerAliases overlay_marker_aliases(const MarkerAliases& server,
                                     const google::protobuf::Map<std::string, std::string>& request,
                                     const std::string& field = "marker_aliases");

}  // namespace motion::server
