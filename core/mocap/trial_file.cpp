#include "core/mocap/trial_file.h"

#include <cctype>

#include "core/mocap/c3d.h"
#include "core/mocap/trial_json.h"
#include "core/mocap/vicon_csv.h"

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

Trial read_trial_file(const std::string& path) {
  if (is_c3d_path(path)) return read_c3d_file(path);
  if (is_json_path(path)) return read_trial_json_file(path).trial;
  return read_vicon_csv_file(path);
}

}  // namespace motion
