// The model repository layout the server loads (as TensorFlow Serving's):
//   <root>/<model name>/<version>/model.ckpt      version = 1, 2, 3, ...
// plus, beside each checkpoint, anything that documents it (training.log).
// A model folder means its highest version.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/io/checkpoint.h"

namespace motion {

inline constexpr const char* kModelFileName = "model.ckpt";

// "1", "2", ...: a whole number without leading zeros, as version folders are named.
bool is_version_folder_name(const std::string& name);
// ".staging-<version>-<pid>": a version being assembled by publish_model_version.
bool is_staging_folder_name(const std::string& name);

// Versions present in a model folder (numeric subfolders holding model.ckpt), ascending.
std::vector<int64_t> model_versions(const std::string& model_dir);

// A checkpoint file stays itself; a model folder becomes the model.ckpt of
// the version a default motiond serves from it (versions.json: the newest
// version not unserved, or the folder's own policy; the newest version when
// none serves). Throws std::runtime_error naming the path when neither
// exists or the folder has no version, and std::invalid_argument for a
// malformed versions.json.
std::string resolve_model_path(const std::string& path);

// Writes `checkpoint` as the next version of `model_dir` (created if needed):
// the version folder is assembled under a temporary name and renamed into
// place, so a reader never sees a version without its complete checkpoint.
// Returns the new version number. `extra_files` (name -> contents) are
// written beside the checkpoint. `before_rename` (if set) runs with the new
// version number after the files are complete and before the folder appears.
int64_t publish_model_version(const std::string& model_dir, const Checkpoint& checkpoint,
                              const std::vector<std::pair<std::string, std::string>>& extra_files = {},
                              const std::function<void(int64_t)>& before_rename = {});

// Removes the staging folders (".staging-<version>-<pid>") that a publish
// left behind when its process died before the rename: those whose process
// no longer exists on this machine, and those named with this process's own
// pid (an earlier process with the same pid, e.g. pid 1 in a container: call
// this before publishing). Returns the folders removed.
std::vector<std::string> remove_abandoned_staging(const std::string& model_dir);

}  // namespace motion
