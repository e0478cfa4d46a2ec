// motion-lab check-models ROOT: loads every version of every model folder as
// motiond would (core/repository/repository_check.h) and says which do not load,
// which version folders are incomplete and which staging folders are left,
// and which version a motiond with the default options serves by default.
// Exit 0 when every folder is sound (staging folders allowed), 1 otherwise.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/repository/repository_check.h"
#include "tools/motion_lab/commands.h"

namespace motion::lab {

namespace {

nlohmann::ordered_json folder_json(const ModelFolderCheck& c) {
  nlohmann::ordered_json versions = nlohmann::ordered_json::array();
  for (const VersionLoadCheck& v : c.versions) {
    versions.push_back({{"version", v.version}, {"kind", v.kind}, {"loads", v.error.empty()}, {"error", v.error}});
  }
  nlohmann::ordered_json default_version = nullptr;
  if (c.default_version) default_version = *c.default_version;
  return {{"model", c.name},
          {"ok", c.ok()},
          {"versions", versions},
          {"default_version", default_version},
          {"incomplete", c.incomplete},
          {"staging", c.staging},
          {"versions_json_error", c.config_error}};
}

void print_folder(const ModelFolderCheck& c) {
  std::printf("%s: %s\n", c.name.c_str(), c.ok() ? "ok" : "FAILED");
  for (const VersionLoadCheck& v : c.versions) {
    std::printf("  version %lld %s: %s\n", static_cast<long long>(v.version), v.kind.c_str(),
                v.error.empty() ? "loads" : ("does not load: " + v.error).c_str());
  }
  for (const std::string& f : c.incomplete) std::printf("  version folder %s: no model.ckpt (incomplete)\n", f.c_str());
  for (const std::string& f : c.staging) std::printf("  staging folder %s (ignored by motiond)\n", f.c_str());
  if (!c.config_error.empty()) std::printf("  versions.json: %s\n", c.config_error.c_str());
  if (c.default_version) {
    std::printf("  serves by default: version %lld\n", static_cast<long long>(*c.default_version));
  } else {
    std::printf("  serves by default: none\n");
  }
}

}  // namespace

void add_check_models_command(CLI::App& app) {
  auto root = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "check-models", "load every version of every model in a model repository as motiond would (exit 1 on a failure)");
  cmd->add_option("root", *root, "the model repository (ROOT/<model>/<version>/model.ckpt)")->required();
  cmd->add_flag("--json", *json, "print one JSON object");
  cmd->callback([root, json] {
    const std::vector<ModelFolderCheck> checks = check_model_repository(*root);
    bool ok = true;
    nlohmann::ordered_json folders = nlohmann::ordered_json::array();
    for (const ModelFolderCheck& c : checks) {
      ok = ok && c.ok();
      if (*json) {
        folders.push_back(folder_json(c));
      } else {
        print_folder(c);
      }
    }
    if (*json) std::printf("%s\n", nlohmann::ordered_json{{"ok", ok}, {"models", folders}}.dump(2).c_str());
    if (!ok) throw CLI::RuntimeError(1);
  });
}

}  // namespace motion::lab
