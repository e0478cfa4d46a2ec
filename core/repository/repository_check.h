// What an operator (or a crash test) asks of a model repository
// (core/io/model_repository.h) on disk: does every version load as motiond
// would load it, and is anything half-written?
//   - a version folder ("3") must hold a model.ckpt that parses (magic,
//     header, CRC, entries) and builds the model its model.kind names;
//   - a version folder without model.ckpt is incomplete (a publish never
//     makes one: it renames a complete staging folder into place);
//   - staging folders (".staging-<version>-<pid>") are reported, not
//     failures: motiond ignores them and removes abandoned ones at start;
//   - versions.json, where present, must parse.
// It also names the version a motiond with the default options
// (--version-policy latest, --default-label stable) gives requests without a
// version.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace motion {

struct VersionLoadCheck {
  int64_t version = 0;
  std::string kind;   // model.kind: "classifier", "generator"
  std::string error;  // empty: it loads
};

struct ModelFolderCheck {
  std::string name;                        // the model folder's name
  std::vector<VersionLoadCheck> versions;  // ascending
  std::vector<std::string> incomplete;     // version folders without model.ckpt
  std::vector<std::string> staging;        // staging folder names
  std::string config_error;                // versions.json, when it does not parse
  std::optional<int64_t> default_version;  // none: no version serves (or versions.json does not parse)
  bool ok() const;
};

// Every model folder under `root` (sorted by name); throws std::runtime_error
// when `root` is not a folder.
std::vector<ModelFolderCheck> check_model_repository(const std::string& root);

// One model folder.
ModelFolderCheck check_model_folder(const std::string& model_dir);

}  // namespace motion
