// Vicon Nexus "Trajectories" CSV (../shared/spec/markers.md, "Trial files"):
// read and write. Reading strips subject prefixes ("ADL001:RSHO" -> "RSHO"),
// converts the unit row (mm or m) to metres, maps empty cells to NaN and stops
// at the first empty line (later blocks such as "Model Outputs" are ignored).
// Malformed input throws MocapFormatError naming the file and line.
//
// What the reader accepts, line by line (1-based, as in the error messages):
//   1  "Trajectories", optionally after a UTF-8 byte-order mark
//   2  the frame rate in Hz: a finite number > 0
//   3  ",," then one marker name every third column (columns 3, 6, ...), the
//      two columns after each name empty; trailing empty columns are ignored
//      (Nexus writes one more than the data rows have). 1 to kMaxMocapMarkers
//      names, unique after the subject prefix is stripped.
//   4  "Frame,Sub Frame" then "X,Y,Z" per marker
//   5  ",," then a unit per coordinate column: "mm", "cm" or "m"
//   6+ data rows: frame number and sub frame (integers >= 0, the pair strictly
//      increasing from row to row), then x,y,z per marker. Every row has all
//      2 + 3 x markers columns, as Nexus writes them (a gap is an empty cell,
//      not a missing one); a shorter row is taken for a truncated file. Extra
//      columns are an error unless they are empty. At least one row, at most
//      kMaxMocapFrames.
// A timed file (a body tracker's, whose frames come at irregular times) has a
// time column between the sub frame and the markers: line 3 starts ",,,"
// (names from column 4, every third column), line 4 "Frame,Sub Frame,Time (s)",
// line 5 ",,s", and every row gives its time in seconds in column 3: a finite
// number, strictly increasing from row to row. The times are read into
// Trial::timestamps_s; frame_rate_hz is then the nominal rate. A frame the
// tracker did not deliver is a missing row (its frame number skipped).
// Lines end in LF or CRLF; cells are trimmed of spaces and tabs; numbers are
// plain decimals (no "nan"/"inf", no quotes). Lines 1-5 may carry trailing
// empty cells. The first empty line (or the end of the input) ends the
// block; anything after it is not read. Limits: kMaxMocapFileBytes for the
// input, 16 MiB for one line (reader_limits.h). A failure never returns a
// partial trial.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>

#include "core/mocap/format_error.h"
#include "core/mocap/trial.h"

namespace motion {

// `source` names the input in error messages (usually the path).
Trial read_vicon_csv(std::istream& in, const std::string& source);
Trial read_vicon_csv_file(const std::string& path);  // id = file stem

// The trial and what the file stores beside it.
struct ViconCsvRead {
  Trial trial;
  std::string units;        // of the first coordinate column: "mm", "cm" or "m"
  int64_t first_frame = 0;  // the frame number of the first row
};
ViconCsvRead read_vicon_csv_with_details(std::istream& in, const std::string& source);
ViconCsvRead read_vicon_csv_file_with_details(const std::string& path);  // id = file stem

struct ViconCsvWriteOptions {
  std::string subject;          // written as "<subject>:<marker>" when not empty
  bool millimetres = true;      // unit row "mm" (Vicon's default) or "m"
  int decimals = 5;             // digits after the decimal point, 0..15 (5 in mm = 10 nm)
  bool byte_order_mark = true;  // start with a UTF-8 BOM, as Nexus does
  int64_t first_frame = 1;      // frame number of the first row (>= 0)
};
// The layout the reader accepts, as Nexus writes it: LF line ends, sub frame
// 0, a gap (NaN) as an empty cell, an empty line after the last row. A trial
// with timestamps_s is written with the time column (microseconds), and its
// frames without any point are left out (missing rows). Throws
// std::invalid_argument for a trial that check_trial_for_writing rejects, bad
// timestamps_s (not one per frame, not finite, not increasing by >= 2 us) or
// bad options, std::runtime_error if the stream fails.
void write_vicon_csv(std::ostream& out, const Trial& trial, const ViconCsvWriteOptions& options = {});
// Atomic: temporary file in the same folder, fsync, rename.
void write_vicon_csv_file(const std::string& path, const Trial& trial, const ViconCsvWriteOptions& options = {});

}  // namespace motion
