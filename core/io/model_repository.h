// The model repository layout the server loads (as TensorFlow Serving's):
//   <root>/<model name>/<version>/model.ckpt      version = 1, 2, 3, ...
// plus, beside each checkpoint, anything that documents it (training.log).
// A model folder means its highest version.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/io/checkpoint.h"

namespace motion {

inline constexpr const char* kModelFileName = "model.ckpt";

// Versions present in a model folder (numeric subfolders holding model.ckpt), ascending.
std::vector<int64_t> model_versions(const std::string& model_dir);

// A checkpoint file stays itself; a model folder becomes its latest
// version's model.ckpt. Throws std::runtime_error naming the path when
// neither exists or the folder has no version.
std::string resolve_model_path(const std::string& path);

// Writes `checkpoint` as the next version of `model_dir` (created if needed):
// the version folder is assembled under a temporary name and renamed into
// place, so a reader never sees a version without its complete checkpoint.
// Returns the new version number. `extra_files` (name -> contents) are
// written beside the checkpoint.
int64_t publish_model_version(const std::string& model_dir, const Checkpoint& checkpoint,
                              const std::vector<std::pair<std::string, std::string>>& extra_files = {});

}  // namespace motion
