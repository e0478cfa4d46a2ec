// C3D (www.c3d.org), the binary biomechanics standard: read and write the 3-D
// POINT data of a file as a Trial. Analog data, events and every other group
// are skipped on read and not written. The reader reads the files of real
// capture systems as BTK and ezc3d read them (docs/data.md lists the files it
// is tested on): a quirk they tolerate is a warning, not a refusal.
//
// The layout read (offsets in bytes; a "block" is 512 bytes, numbered from 1):
//   header (block 1): byte 0 the parameter section's block, byte 1 the magic
//     0x50; 16-bit words (1-based) 2 point count, 3 analog samples per frame
//     (all channels), 4/5 first/last frame, 7-8 scale (float), 9 first data
//     block, 10 analog samples per channel, 11-12 frame rate (float).
//   parameter section: a 4-byte header (bytes 0-1 ignored, as the standard
//     says; byte 2 the number of blocks; byte 3 the processor type: 84 Intel,
//     little-endian IEEE; 85 DEC, little-endian integers and VAX F floats; 86
//     MIPS/SGI, big-endian IEEE; all three are read and written), then groups
//     and parameters (c3d_parameters.h, with its recovery from broken
//     offsets and damaged parameters).
//   used from group POINT: USED (int16, read as unsigned), SCALE, RATE,
//     DATA_START (int16, unsigned), FRAMES (int16 read as unsigned, or float),
//     LONG_FRAMES (float, if present), LABELS then LABELS2, LABELS3, ... (char
//     [length, count]; names as c3d_labels.h gives them), UNITS ("mm", "cm"
//     or "m"; "mm" when absent or blank); from group ANALOG: USED, for the
//     error on an analog-only file. A parameter wins over its header field;
//     the two must agree on the point count, the data block and the sign of
//     the scale. TRIAL:ACTUAL_END_FIELD is not read.
//   data: per frame, per point x, y, z and a residual word, then the frame's
//     analog samples (skipped). POINT:SCALE < 0: 32-bit floats, values as
//     stored; > 0: int16 times the scale. A residual word < 0 marks the point
//     invalid: a gap (NaN) in the trial, as is a non-finite float.
//
// What is read with a warning ("byte N: ..." in C3dRead::warnings):
//   - a parameter section header giving 0 blocks (parameters looked for up to
//     the data), or a section without parameters: the header alone gives
//     points, frames, rate and scale;
//   - a parameter section whose stated block count runs into the data block
//     the header names: the parameters end where the data starts;
//   - POINT:DATA_START of 0 (unset): the header's data block is read;
//   - broken next-item offsets and damaged parameters (c3d_parameters.h);
//   - empty, missing or duplicate labels (c3d_labels.h);
//   - POINT:FRAMES (or LONG_FRAMES) disagreeing with the header's frame
//     range: the header's range is read, unless its last frame is saturated
//     at 65535 and the parameter gives more, or the range is empty;
//   - data cut short: the complete frames the file stores are read.
//
// Malformed input throws MocapFormatError naming the source and the byte
// offset of the problem: a file shorter than its header or parameter section,
// data without one complete frame, a bad magic or processor type, a parameter
// block pointer outside the file, no 3-D points ("no 3-D points; N analog
// channels" for an analog-only file), absurd counts (reader_limits.h), zero
// frames, an unknown unit, a rate <= 0 or a zero or non-finite scale, a data
// block inside the parameter section or past the end of the file, and the
// disagreements above. A failure never returns a partial trial.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/mocap/format_error.h"
#include "core/mocap/trial.h"

namespace motion {

struct C3dRead {
  Trial trial;
  int64_t first_frame = 1;            // the header's first frame number
  std::string units = "mm";           // POINT:UNITS as read: "mm", "cm" or "m"
  std::vector<std::string> warnings;  // "byte N: what was tolerated and how it was read"
};

// `source` names the input in error messages (usually the path). id is left empty.
C3dRead read_c3d_with_warnings(std::string_view bytes, const std::string& source);
C3dRead read_c3d_file_with_warnings(const std::string& path);  // id = file stem; unreadable file: MocapFormatError
// As above; the warnings go to the log (std::clog) as "<source>: warning: ...".
Trial read_c3d(std::string_view bytes, const std::string& source);
Trial read_c3d_file(const std::string& path);

enum class C3dStorage {
  kFloat,    // 32-bit floats: float32 precision (about 0.1 um at 1 m in mm)
  kInteger,  // int16 times POINT:SCALE = max |coordinate| / 32000 (about 0.06 mm for a 2 m range)
};

enum class C3dProcessor { kIntel = 84, kDec = 85, kMips = 86 };

struct C3dWriteOptions {
  C3dStorage storage = C3dStorage::kFloat;
  bool millimetres = true;  // POINT:UNITS "mm" (the usual) or "m"
  std::string subject;      // labels written as "<subject>:<marker>" when not empty
  C3dProcessor processor = C3dProcessor::kIntel;
  int64_t first_frame = 1;  // header word 4, 1..65535
};

// Header, parameter groups POINT (USED, SCALE, RATE, DATA_START, FRAMES,
// UNITS, LABELS / LABELS2 ...) and ANALOG (USED = 0, RATE = 0), data from the
// block after the parameters. A gap is written as residual -1 with zero
// coordinates (a marker with any NaN coordinate becomes a gap), a present
// point as residual 0. More than 65535 frames: the header's last frame is
// 65535 and POINT:FRAMES a float. Throws std::invalid_argument for a trial
// check_trial_for_writing rejects, a label longer than 255 bytes or not
// printable ASCII, coordinates beyond float range, or parameters that do not
// fit the 255 blocks a parameter section can have.
std::string write_c3d(const Trial& trial, const C3dWriteOptions& options = {});
// Atomic: temporary file in the same folder, fsync, rename.
void write_c3d_file(const std::string& path, const Trial& trial, const C3dWriteOptions& options = {});

}  // namespace motion
