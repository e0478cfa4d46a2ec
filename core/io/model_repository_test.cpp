// The model repository: the hook before a version appears, abandoned staging folders, and a folder
// resolved to the version it serves.
#include "core/io/model_repository.h"

#include "core/io/version_policy.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace motion {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Checkpoint small_checkpoint() {
  Checkpoint c;
  c.tensors.emplace_back("w", TensorF::from_vector({2}, {1, 2}));
  c.metadata["model.kind"] = "test";
  return c;
}

pid_t finished_process() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

TEST(ModelRepository, BeforeRenameRunsWithTheNewVersionBeforeItsFolderAppears) {
  const fs::path dir = fresh_dir("motion_repo_before_rename");
  int64_t seen = 0;
  bool folder_existed = true;
  EXPECT_EQ(publish_model_version(dir.string(), small_checkpoint(), {},
                                  [&](int64_t v) {
                                    seen = v;
                                    folder_existed = fs::exists(dir / std::to_string(v));
                                  }),
            1);
  EXPECT_EQ(seen, 1);
  EXPECT_FALSE(folder_existed);
  // A failure there publishes nothing and leaves no staging folder.
  EXPECT_THROW(
      publish_model_version(dir.string(), small_checkpoint(), {}, [](int64_t) { throw std::runtime_error("no"); }),
      std::runtime_error);
  EXPECT_EQ(model_versions(dir.string()), (std::vector<int64_t>{1}));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(ModelRepository, RemovesStagingFoldersOfProcessesThatAreGone) {
  const fs::path dir = fresh_dir("motion_repo_staging");
  const fs::path dead = dir / (".staging-3-" + std::to_string(finished_process()));
  const fs::path own = dir / (".staging-4-" + std::to_string(::getpid()));
  const fs::path alive = dir / (".staging-5-" + std::to_string(::getppid()));
  const fs::path other = dir / ".notes";
  for (const fs::path& p : {dead, own, alive, other}) fs::create_directories(p);
  std::ofstream(dead / kModelFileName) << "half";
  const std::vector<std::string> removed = remove_abandoned_staging(dir.string());
  EXPECT_EQ(removed.size(), 2u);
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(own));
  EXPECT_TRUE(fs::exists(alive));  // a publish still running in another process
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(remove_abandoned_staging((dir / "missing").string()).empty());
  fs::remove_all(dir);
}

TEST(ModelRepository, AFolderResolvesToTheVersionItServes) {
  const fs::path dir = fresh_dir("resolve_served");
  for (int v = 0; v < 3; ++v) publish_model_version(dir.string(), small_checkpoint());
  const auto version_of = [&] { return fs::path(resolve_model_path(dir.string())).parent_path().filename().string(); };
  EXPECT_EQ(version_of(), "3");
  VersionConfig config;
  config.unserved = {3};  // a candidate the gate refused
  write_version_config(dir.string(), config);
  EXPECT_EQ(version_of(), "2");
  config.policy = VersionPolicy::parse("specific:1");
  write_version_config(dir.string(), config);
  EXPECT_EQ(version_of(), "1");
  config = {};
  config.unserved = {1, 2, 3};  // nothing serves: the newest
  write_version_config(dir.string(), config);
  EXPECT_EQ(version_of(), "3");
  EXPECT_EQ(resolve_model_path((dir / "2" / kModelFileName).string()), (dir / "2" / kModelFileName).string());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace motion
