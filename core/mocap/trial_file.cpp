#include "core/mocap/trial_file.h"

#include <cctype>

#include "core/mocap/c3d.h"
#include "core/mocap/vicon_csv.h"

namespace motion {

bool is_c3d_path(const std::string& path) {
  static const std::string suffix = ".c3d";
  if (path.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(path[path.size() - suffix.size() + i])) != suffix[i]) return false;
  }
  return true;
}

Trial read_trial_file(const std::string& path) {
  return is_c3d_path(path) ? read_c3d_file(path) : read_vicon_csv_file(path);
}

}  // namespace motion
