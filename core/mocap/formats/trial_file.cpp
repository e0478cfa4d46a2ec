#include "core/mocap/formats/trial_file.h"

#include <cctype>
#include <iostream>

#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/vicon_csv.h"

namespace motion {

namespace {

bool ends_with_lowercase(const std::string& path, const std::string& suffix) {
  if (path.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(path[path.size() - suffix.size() + i])) != suffix[i]) return false;
  }
  return true;
}

}  // namespace

bool is_c3d_path(const std::string& path) { return ends_with_lowercase(path, ".c3d"); }
bool is_json_path(const std::string& path) { return ends_with_lowercase(path, ".json"); }
bool is_csv_path(const std::string& path) { return ends_with_lowercase(path, ".csv"); }

TrialFormat trial_format_of(const std::string& path) {
  if (is_c3d_path(path)) return TrialFormat::kC3d;
  if (is_json_path(path)) return TrialFormat::kJson;
  return TrialFormat::kViconCsv;
}

const char* trial_format_name(TrialFormat format) {
  switch (format) {
    case TrialFormat::kC3d:
      return "C3D";
    case TrialFormat::kJson:
      return "JSON";
    case TrialFormat::kViconCsv:
      break;
  }
  return "Vicon CSV";
}

TrialFileRead read_trial_file_with_details(const std::string& path) {
  TrialFileRead out;
  out.format = trial_format_of(path);
  if (out.format == TrialFormat::kC3d) {
    C3dRead read = read_c3d_file_with_warnings(path);
    out.trial = std::move(read.trial);
    out.units = read.units;
    out.first_frame = read.first_frame;
    out.warnings = std::move(read.warnings);
  } else if (out.format == TrialFormat::kJson) {
    TrialJson read = read_trial_json_file(path);
    out.trial = std::move(read.trial);
    out.json_extras = read.extras;
  } else {
    ViconCsvRead read = read_vicon_csv_file_with_details(path);
    out.trial = std::move(read.trial);
    out.units = read.units;
    out.first_frame = read.first_frame;
  }
  return out;
}

Trial read_trial_file(const std::string& path) {
  TrialFileRead read = read_trial_file_with_details(path);
  for (const std::string& w : read.warnings) std::clog << path << ": warning: " << w << "\n";
  return std::move(read.trial);
}

}  // namespace motion
