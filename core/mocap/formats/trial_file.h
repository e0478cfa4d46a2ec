// Reads a trial file by its extension: .c3d as C3D, .json as a trial JSON
// file (trial_json.h), anything else as a Vicon Nexus Trajectories CSV.
// Errors are MocapFormatError naming the file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/mocap/formats/trial_json.h"
#include "core/mocap/trial.h"

namespace motion {

enum class TrialFormat { kViconCsv, kC3d, kJson };

bool is_c3d_path(const std::string& path);             // ends in .c3d, any case
bool is_json_path(const std::string& path);            // ends in .json, any case
bool is_csv_path(const std::string& path);             // ends in .csv, any case
TrialFormat trial_format_of(const std::string& path);  // by the rule above
const char* trial_format_name(TrialFormat format);     // "Vicon CSV", "C3D", "JSON"

// The trial and what its file stores beside it.
struct TrialFileRead {
  Trial trial;
  TrialFormat format = TrialFormat::kViconCsv;
  std::string units = "m";            // as stored: "mm", "cm" or "m" (JSON: "m")
  int64_t first_frame = 1;            // CSV: the first row's frame number; C3D: the header's; JSON: 1
  std::vector<std::string> warnings;  // what the reader tolerated (C3D, c3d.h)
  TrialJsonExtras json_extras;        // JSON only
};

TrialFileRead read_trial_file_with_details(const std::string& path);
// The trial alone; warnings go to the log (std::clog) as "<path>: warning: ...".
Trial read_trial_file(const std::string& path);

}  // namespace motion
