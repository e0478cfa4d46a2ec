// The repository check: loadable versions, broken and incomplete ones, staging folders, versions.json,
// and the version a default motiond serves.
#include "core/repository/repository_check.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/io/model_repository.h"
#include "core/io/version_policy.h"
#include "tests/support/classifier_fixtures.h"
#include "tests/support/generator_fixtures.h"

namespace motion {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class RepositoryCheckTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("motion_repo_check_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(RepositoryCheckTest, EveryVersionLoadsInAHealthyRepository) {
  const std::string classifier = (root_ / "classifier-balance").string();
  const std::string generator = (root_ / "generator-cond").string();
  publish_model_version(classifier, testing_support::constant_classifier(Task::kBalance, 0).to_checkpoint());
  publish_model_version(classifier, testing_support::constant_classifier(Task::kBalance, 1).to_checkpoint());
  publish_model_version(generator, testing_support::untrained_generator_model().to_checkpoint());
  fs::create_directories(fs::path(classifier) / ".staging-3-999999");
  const std::vector<ModelFolderCheck> checks = check_model_repository(root_.string());
  ASSERT_EQ(checks.size(), 2u);
  EXPECT_EQ(checks[0].name, "classifier-balance");
  ASSERT_EQ(checks[0].versions.size(), 2u);
  EXPECT_EQ(checks[0].versions[1].version, 2);
  EXPECT_EQ(checks[0].versions[1].kind, "classifier");
  EXPECT_EQ(checks[0].staging, (std::vector<std::string>{".staging-3-999999"}));
  EXPECT_TRUE(checks[0].ok()) << "a staging folder is not a failure";
  EXPECT_EQ(checks[1].versions.at(0).kind, "generator");
  EXPECT_TRUE(checks[1].ok());
  EXPECT_EQ(checks[0].default_version, 2) << "latest: the newest version";
  EXPECT_EQ(checks[1].default_version, 1);
}

TEST_F(RepositoryCheckTest, TheDefaultVersionFollowsUnservedLabelsAndPoliciesAndSkipsBrokenVersions) {
  const std::string classifier = (root_ / "classifier-balance").string();
  for (int i = 0; i < 4; ++i)
    publish_model_version(classifier, testing_support::constant_classifier(Task::kBalance, 0).to_checkpoint());
  VersionConfig config;
  config.unserved = {4};
  write_version_config(classifier, config);
  EXPECT_EQ(check_model_folder(classifier).default_version, 3) << "the gate's unserved candidate is skipped";

  const fs::path third = fs::path(classifier) / "3" / kModelFileName;
  fs::resize_file(third, fs::file_size(third) / 2);
  EXPECT_EQ(check_model_folder(classifier).default_version, 2) << "a version that does not load does not serve";

  config.labels = {{"stable", 1}};
  write_version_config(classifier, config);
  EXPECT_EQ(check_model_folder(classifier).default_version, 1) << "the stable label names the default";

  config.labels = {{"stable", 3}};
  config.policy = VersionPolicy::parse("specific:4");
  write_version_config(classifier, config);
  EXPECT_EQ(check_model_folder(classifier).default_version, 4) << "a broken labelled version gives way to the policy";

  config.policy = VersionPolicy::parse("specific:3");
  write_version_config(classifier, config);
  EXPECT_EQ(check_model_folder(classifier).default_version, std::nullopt) << "nothing in the policy loads";
}

TEST_F(RepositoryCheckTest, BrokenIncompleteAndMisconfiguredFoldersFail) {
  const std::string classifier = (root_ / "classifier-balance").string();
  publish_model_version(classifier, testing_support::constant_classifier(Task::kBalance, 0).to_checkpoint());
  publish_model_version(classifier, testing_support::constant_classifier(Task::kBalance, 0).to_checkpoint());
  const fs::path second = fs::path(classifier) / "2" / kModelFileName;
  const auto size = fs::file_size(second);
  fs::resize_file(second, size / 2);  // half-written
  fs::create_directories(fs::path(classifier) / "3");
  ModelFolderCheck check = check_model_folder(classifier);
  EXPECT_FALSE(check.ok());
  ASSERT_EQ(check.versions.size(), 2u);
  EXPECT_TRUE(check.versions[0].error.empty()) << check.versions[0].error;
  EXPECT_FALSE(check.versions[1].error.empty());
  EXPECT_EQ(check.incomplete, (std::vector<std::string>{"3"}));

  const std::string other = (root_ / "classifier-weight").string();
  publish_model_version(other, testing_support::constant_classifier(Task::kWeight, 0).to_checkpoint());
  std::ofstream(fs::path(other) / kVersionConfigFileName) << "{\"policy\": 7}";
  check = check_model_folder(other);
  EXPECT_FALSE(check.ok());
  EXPECT_THAT(check.config_error, HasSubstr(kVersionConfigFileName));
  EXPECT_EQ(check.default_version, std::nullopt) << "no default is named from a versions.json that does not parse";
  EXPECT_THROW(check_model_repository((root_ / "missing").string()), std::runtime_error);
}

}  // namespace
}  // namespace motion
