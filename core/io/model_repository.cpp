#include "core/io/model_repository.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "core/io/atomic_file.h"
#include "core/io/fault_point.h"
#include "core/io/version_policy.h"

namespace motion {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kStagingPrefix = ".staging-";

// The pid in ".staging-<version>-<pid>", or 0.
pid_t staging_pid(const std::string& name) {
  if (!is_staging_folder_name(name)) return 0;
  const std::size_t dash = name.rfind('-');
  if (dash == std::string::npos || dash < kStagingPrefix.size()) return 0;
  const std::string pid = name.substr(dash + 1);
  if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) return 0;
  return static_cast<pid_t>(std::stol(pid));
}

bool process_exists(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

}  // namespace

bool is_version_folder_name(const std::string& s) {
  if (s.empty() || s.size() > 18) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return s[0] != '0';
}

bool is_staging_folder_name(const std::string& name) { return name.rfind(kStagingPrefix, 0) == 0; }

std::vector<std::string> remove_abandoned_staging(const std::string& model_dir) {
  std::vector<std::string> removed;
  std::error_code ec;
  if (!fs::is_directory(model_dir, ec)) return removed;
  std::vector<fs::path> abandoned;
  for (const auto& entry : fs::directory_iterator(model_dir, ec)) {
    const pid_t pid = staging_pid(entry.path().filename().string());
    if (pid > 0 && entry.is_directory(ec) && (pid == ::getpid() || !process_exists(pid))) {
      abandoned.push_back(entry.path());
    }
  }
  for (const fs::path& path : abandoned) {
    fs::remove_all(path, ec);
    if (!ec) removed.push_back(path.string());
  }
  return removed;
}

std::vector<int64_t> model_versions(const std::string& model_dir) {
  std::vector<int64_t> versions;
  std::error_code ec;
  if (!fs::is_directory(model_dir, ec)) return versions;
  for (const auto& entry : fs::directory_iterator(model_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory(ec) && is_version_folder_name(name) &&
        fs::is_regular_file(entry.path() / kModelFileName, ec)) {
      versions.push_back(std::stoll(name));
    }
  }
  std::sort(versions.begin(), versions.end());
  return versions;
}

std::string resolve_model_path(const std::string& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return path;
  if (!fs::is_directory(path, ec)) throw std::runtime_error("model '" + path + "': no such file or folder");
  if (fs::is_regular_file(fs::path(path) / kModelFileName, ec)) return (fs::path(path) / kModelFileName).string();
  const std::vector<int64_t> versions = model_versions(path);
  if (versions.empty()) {
    throw std::runtime_error("model folder '" + path + "' has no version (expected " + path + "/<N>/" + kModelFileName +
                             ")");
  }
  const VersionConfig config = read_version_config(path);
  const std::optional<int64_t> served =
      default_version(config.policy.value_or(VersionPolicy{}), config, versions, "", [](int64_t) { return true; });
  return (fs::path(path) / std::to_string(served.value_or(versions.back())) / kModelFileName).string();
}

int64_t publish_model_version(const std::string& model_dir, const Checkpoint& checkpoint,
                              const std::vector<std::pair<std::string, std::string>>& extra_files,
                              const std::function<void(int64_t)>& before_rename) {
  fs::create_directories(model_dir);
  const std::vector<int64_t> versions = model_versions(model_dir);
  const int64_t version = versions.empty() ? 1 : versions.back() + 1;
  const fs::path staging =
      fs::path(model_dir) / (".staging-" + std::to_string(version) + "-" + std::to_string(::getpid()));
  fs::remove_all(staging);
  fs::create_directories(staging);
  fault_point("publish.staging-created");
  try {
    save_checkpoint((staging / kModelFileName).string(), checkpoint);
    fault_point("publish.checkpoint-written");
    for (const auto& [name, contents] : extra_files) write_file_atomically((staging / name).string(), contents);
    fault_point("publish.files-written");
    const fs::path target = fs::path(model_dir) / std::to_string(version);
    if (before_rename) before_rename(version);
    fault_point("publish.ready-to-rename");
    if (::rename(staging.c_str(), target.c_str()) != 0) {
      const int error = errno;
      throw std::runtime_error("cannot publish '" + target.string() + "': " + std::strerror(error));
    }
    fault_point("publish.renamed");
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staging, ec);
    throw;
  }
  return version;
}

}  // namespace motion
