// Reads a trial file by its extension: .c3d as C3D, .json as a trial JSON
// file (trial_json.h), anything else as a Vicon Nexus Trajectories CSV.
// Errors are MocapFormatError naming the file.
#pragma once

#include <string>

#include "core/mocap/trial.h"

namespace motion {

bool is_c3d_path(const std::string& path);   // ends in .c3d, any case
bool is_json_path(const std::string& path);  // ends in .json, any case
Trial read_trial_file(const std::string& path);

}  // namespace motion
