#include "core/repository/repository_check.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "core/classify/classifier_model.h"
#include "core/generate/generator_model.h"
#include "core/io/checkpoint.h"
#include "core/io/model_repository.h"
#include "core/io/version_policy.h"

namespace motion {
namespace fs = std::filesystem;

namespace {

// Loads `path` as motiond's registry does: the checkpoint, then the model of its kind.
VersionLoadCheck load_version(int64_t version, const std::string& path) {
  VersionLoadCheck check;
  check.version = version;
  try {
    const Checkpoint checkpoint = load_checkpoint(path);
    const auto kind = checkpoint.metadata.find("model.kind");
    check.kind = kind == checkpoint.metadata.end() ? "" : kind->second;
    if (check.kind == "classifier") {
      (void)ClassifierModel::from_checkpoint(checkpoint, path);
    } else if (check.kind == "generator") {
      (void)GeneratorModel::from_checkpoint(checkpoint, path);
    } else {
      check.error = "model.kind '" + check.kind + "' is not a model the server can serve";
    }
  } catch (const std::exception& e) {
    check.error = e.what();
  }
  return check;
}

}  // namespace

bool ModelFolderCheck::ok() const {
  return incomplete.empty() && config_error.empty() &&
         std::all_of(versions.begin(), versions.end(), [](const VersionLoadCheck& v) { return v.error.empty(); });
}

ModelFolderCheck check_model_folder(const std::string& model_dir) {
  ModelFolderCheck check;
  check.name = fs::path(model_dir).filename().string();
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(model_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory(ec)) continue;
    if (is_staging_folder_name(name)) check.staging.push_back(name);
    if (is_version_folder_name(name) && !fs::is_regular_file(entry.path() / kModelFileName, ec)) {
      check.incomplete.push_back(name);
    }
  }
  std::sort(check.staging.begin(), check.staging.end());
  std::sort(check.incomplete.begin(), check.incomplete.end());
  const std::vector<int64_t> on_disk = model_versions(model_dir);
  for (int64_t v : on_disk) {
    check.versions.push_back(load_version(v, (fs::path(model_dir) / std::to_string(v) / kModelFileName).string()));
  }
  try {
    const VersionConfig config = read_version_config(model_dir);
    const auto loads = [&](int64_t v) {
      return std::any_of(check.versions.begin(), check.versions.end(),
                         [v](const VersionLoadCheck& c) { return c.version == v && c.error.empty(); });
    };
    check.default_version = default_version(config.policy.value_or(VersionPolicy{}), config, on_disk, "stable", loads);
  } catch (const std::exception& e) {
    check.config_error = e.what();
  }
  return check;
}

std::vector<ModelFolderCheck> check_model_repository(const std::string& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw std::runtime_error("model repository '" + root + "': not a folder");
  std::vector<std::string> folders;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    if (entry.is_directory(ec)) folders.push_back(entry.path().string());
  }
  std::sort(folders.begin(), folders.end());
  std::vector<ModelFolderCheck> checks;
  for (const std::string& folder : folders) checks.push_back(check_model_folder(folder));
  return checks;
}

}  // namespace motion
