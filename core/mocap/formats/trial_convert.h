// A trial file converted into another format, each chosen by its extension
// (.csv Vicon CSV, .c3d C3D, .json trial JSON; trial_file.h): the frame rate,
// the gaps, the units and the first frame number are kept, and with an alias
// file the markers are selected and renamed onto the canonical 16
// (marker_mapping.h) on the way.
//
// What a format cannot hold is reported in TrialConversion::notes: C3D
// stores a point whole, so a sample with one or two coordinates missing is
// written as a gap; C3D frame numbers are 1..65535 (else the first is 1);
// CSV and C3D are written in mm or m (cm is written as mm); JSON is metres
// and carries the trial's labels and extras, CSV and C3D neither.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/trial_file.h"
#include "core/mocap/naming/marker_mapping.h"

namespace motion {

struct TrialConvertOptions {
  std::optional<MarkerAliases> markers;  // when set: map onto the canonical markers
  std::string units;                     // "mm" or "m"; empty: the input's
  std::string subject;                   // CSV and C3D labels "<subject>:<marker>"
  C3dStorage c3d_storage = C3dStorage::kFloat;
};

struct TrialConversion {
  TrialFileRead input;  // as read, before the marker mapping
  TrialFormat output_format = TrialFormat::kViconCsv;
  std::string output_units;  // "mm" or "m"
  int64_t output_first_frame = 1;
  std::optional<MarkerMappingReport> mapping;
  std::vector<std::string> notes;  // what the output format could not keep
  Trial written;
};

// Reads `in`, writes `out` atomically. Throws MocapFormatError for an input
// the reader rejects, std::invalid_argument for an output name without a
// known extension, the same file for both, units other than mm or m, a
// subject with a ':', or a mapping map_to_canonical_markers rejects.
TrialConversion convert_trial_file(const std::string& in, const std::string& out, const TrialConvertOptions& options);

}  // namespace motion
