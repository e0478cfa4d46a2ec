// C3D (www.c3d.org), the binary biomechanics standard: read and write the 3-D
// POINT data of a file as a Trial. Analog data, events and every other group
// are skipped on read and not written.
//
// The layout read (offsets in bytes; a "block" is 512 bytes, numbered from 1):
//   header (block 1): byte 0 the parameter section's block, byte 1 the magic
//     0x50; 16-bit words (1-based) 2 point count, 3 analog samples per frame
//     (all channels), 4/5 first/last frame, 7-8 scale (float), 9 first data
//     block, 11-12 frame rate (float).
//   parameter section: a 4-byte header (bytes 0-1 ignored, as the standard
//     says; byte 2 the number of blocks; byte 3 the processor type: 84 Intel,
//     little-endian IEEE; 85 DEC, little-endian integers and VAX F floats; 86
//     MIPS/SGI, big-endian IEEE; all three are read and written), then groups
//     and parameters: name length (negative = locked) and group id (negative
//     = group), the name, a 16-bit offset from that word to the next item (0
//     = last item), then for a parameter its type (-1 char, 1 byte, 2 int16,
//     4 float), dimensions and data. Parameters may come before their group.
//   used from group POINT: USED (int16, read as unsigned), SCALE, RATE,
//     DATA_START (int16, unsigned), FRAMES (int16 read as unsigned, or float),
//     LONG_FRAMES (float, if present), LABELS then LABELS2, LABELS3, ... (char
//     [length, count], trailing spaces trimmed, subject prefix stripped),
//     UNITS ("mm", "cm" or "m"; "mm" when absent or blank). A parameter wins
//     over its header field; the two must agree where both are given (point
//     count, data block, the sign of the scale, and the frame count unless
//     the header's last frame is saturated at 65535). TRIAL:ACTUAL_END_FIELD
//     is not read.
//   data: per frame, per point x, y, z and a residual word, then the frame's
//     analog samples (skipped). POINT:SCALE < 0: 32-bit floats, values as
//     stored; > 0: int16 times the scale. A residual word < 0 marks the point
//     invalid: a gap (NaN) in the trial, as is a non-finite float.
//
// Malformed input throws MocapFormatError naming the source and the byte
// offset of the problem: a file shorter than its header, parameter section or
// data says, a bad magic or processor type, a parameter block pointer or a
// next-item offset outside the file or section, an unknown parameter type,
// absurd counts (reader_limits.h), zero points or frames, fewer labels than
// points, empty or duplicate labels, an unknown unit, a rate <= 0 or a zero
// or non-finite scale, a data block inside the parameter section or past the
// end of the file. A failure never returns a partial trial.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/mocap/format_error.h"
#include "core/mocap/trial.h"

namespace motion {

// `source` names the input in error messages (usually the path). id is left empty.
Trial read_c3d(std::string_view bytes, const std::string& source);
Trial read_c3d_file(const std::string& path);  // id = file stem; an unreadable file throws MocapFormatError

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
