#include "core/io/model_repository.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "core/io/atomic_file.h"

namespace motion {
namespace fs = std::filesystem;

namespace {

bool is_version_name(const std::string& s) {
  if (s.empty() || s.size() > 18) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return s[0] != '0';
}

}  // namespace

std::vector<int64_t> model_versions(const std::string& model_dir) {
  std::vector<int64_t> versions;
  std::error_code ec;
  if (!fs::is_directory(model_dir, ec)) return versions;
  for (const auto& entry : fs::directory_iterator(model_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory(ec) && is_version_name(name) && fs::is_regular_file(entry.path() / kModelFileName, ec)) {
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
  return (fs::path(path) / std::to_string(versions.back()) / kModelFileName).string();
}

int64_t publish_model_version(const std::string& model_dir, const Checkpoint& checkpoint,
                              const std::vector<std::pair<std::string, std::string>>& extra_files) {
  fs::create_directories(model_dir);
  const std::vector<int64_t> versions = model_versions(model_dir);
  const int64_t version = versions.empty() ? 1 : versions.back() + 1;
  const fs::path staging =
      fs::path(model_dir) / (".staging-" + std::to_string(version) + "-" + std::to_string(::getpid()));
  fs::remove_all(staging);
  fs::create_directories(staging);
  try {
    save_checkpoint((staging / kModelFileName).string(), checkpoint);
    for (const auto& [name, contents] : extra_files) write_file_atomically((staging / name).string(), contents);
    const fs::path target = fs::path(model_dir) / std::to_string(version);
    if (::rename(staging.c_str(), target.c_str()) != 0) {
      const int error = errno;
      throw std::runtime_error("cannot publish '" + target.string() + "': " + std::strerror(error));
    }
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staging, ec);
    throw;
  }
  return version;
}

}  // namespace motion
