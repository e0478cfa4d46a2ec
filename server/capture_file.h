// A Sequence given as a capture file (motion.v1.CaptureFile): checked, then
// read with core's readers (C3D, Vicon Nexus Trajectories CSV) into a raw
// trial (of the sequence's point_set: a tracker's file holds its points).
// Errors are RequestError INVALID_ARGUMENT naming the field: a field set
// beside the file, an unknown format, a malformed file (the reader's message
// with its byte or line), or a trial past the frame, rate or coordinate
// limits.
#pragma once

#include <cstdint>
#include <string>

#include "core/mocap/trial.h"
#include "motion/v1/motion.pb.h"
#include "server/limits.h"

namespace motion::server {

// Working memory of reading a file, per byte of it: its coordinates as
// doubles (at most 8 bytes per file byte: a CSV's empty cell is one comma),
// the reader's growing copy and the canonical and working copies after it.
inline constexpr uint64_t kCaptureFileMemoryPerByte = 24;

// The file of `sequence` (`field` its path, e.g. "sequences[0]") as a trial;
// its id is the sequence's id, else the field.
Trial trial_from_capture_file(const v1::Sequence& sequence, const std::string& field, const Limits& limits);

}  // namespace motion::server
