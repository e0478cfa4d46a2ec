// The model registry: version policies (the server's default and the
// folder's versions.json, hot reload), labels and version selectors, start-up
// with a broken newest version, staging folders, publishes serialised with
// reloads, and durable configuration changes.
#include "server/model_registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/io/model_repository.h"
#include "tests/support/classifier_fixtures.h"

namespace motion::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ModelRegistryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("motion_registry_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string dir() const { return (root_ / "classifier-balance").string(); }
  int64_t publish(uint64_t seed = 3) {
    return publish_model_version(dir(), testing_support::fitted_classifier(Task::kBalance, seed).to_checkpoint());
  }
  void break_version(int64_t v) {
    fs::create_directories(fs::path(dir()) / std::to_string(v));
    std::ofstream(fs::path(dir()) / std::to_string(v) / kModelFileName) << "MOTNCKPT but not really a checkpoint";
  }
  void write_config(const std::string& json) { std::ofstream(fs::path(dir()) / kVersionConfigFileName) << json; }
  static ModelStatus status(const ModelRegistry& r) { return r.list().at(0); }
  static std::string not_serving(const ModelRegistry& r, const VersionSelector& s) {
    try {
      r.classifier(Task::kBalance, s);
    } catch (const VersionNotServing& e) {
      return e.what();
    }
    return "";
  }

  fs::path root_;
};

TEST_F(ModelRegistryTest, TheDefaultPolicyServesTheNewestVersion) {
  publish();
  publish(4);
  ModelRegistry r(root_.string());
  r.reload();
  EXPECT_EQ(status(r).version, 2);
  EXPECT_EQ(status(r).state.serving, (std::vector<int64_t>{2}));
  EXPECT_EQ(status(r).policy, "latest");
  EXPECT_FALSE(status(r).policy_from_file);
  EXPECT_EQ(r.classifier(Task::kBalance)->version, 2);
}

TEST_F(ModelRegistryTest, PoliciesFromTheServerDefaultAndTheFolderApplyAtReload) {
  for (uint64_t seed : {3, 4, 5}) publish(seed);
  ModelRegistry r(root_.string(), {VersionPolicy::parse("latest:2"), "stable"});
  r.reload();
  EXPECT_EQ(status(r).state.serving, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(status(r).version, 3);
  EXPECT_EQ(r.classifier(Task::kBalance, {2, ""})->version, 2);
  write_config(R"({"policy": "specific:1"})");
  r.reload();  // hot reload applies the changed policy
  EXPECT_EQ(status(r).state.serving, (std::vector<int64_t>{1}));
  EXPECT_EQ(status(r).version, 1);
  EXPECT_TRUE(status(r).policy_from_file);
  EXPECT_THAT(not_serving(r, {3, ""}),
              HasSubstr("model classifier-balance: version 3 is not serving (serving versions 1"));
  // Unserved versions are skipped by latest.
  write_config(R"({"policy": "latest", "unserved": [3]})");
  r.reload();
  EXPECT_EQ(status(r).version, 2);
}

TEST_F(ModelRegistryTest, LabelsNameVersionsThatServeAndTheDefaultLabelWins) {
  for (uint64_t seed : {3, 4, 5}) publish(seed);
  write_config(R"({"labels": {"stable": 1, "canary": 3}})");
  ModelRegistry r(root_.string());
  r.reload();
  EXPECT_EQ(status(r).state.serving, (std::vector<int64_t>{1, 3}));  // latest (3) and the labelled ones
  EXPECT_EQ(status(r).version, 1);                                   // stable
  EXPECT_EQ(r.classifier(Task::kBalance)->version, 1);
  EXPECT_EQ(r.classifier(Task::kBalance, {0, "canary"})->version, 3);
  EXPECT_EQ(r.classifier(Task::kBalance, {0, "stable"})->version, 1);
  EXPECT_THAT(not_serving(r, {0, "nightly"}), HasSubstr("label 'nightly' is not serving"));
  EXPECT_THAT(not_serving(r, {2, ""}), HasSubstr("serving versions 1, 3; labels canary=3, stable=1"));
  ModelRegistry other_label(root_.string(), {VersionPolicy{}, "canary"});
  other_label.reload();
  EXPECT_EQ(status(other_label).version, 3);
}

TEST_F(ModelRegistryTest, StartUpServesTheNewestVersionThatLoadsAndReportsTheFailedOne) {
  publish();
  break_version(2);
  ModelRegistry r(root_.string());
  std::vector<ServingState> changes;
  r.on_change = [&](const std::string&, const ServingState&, const ServingState& after) { changes.push_back(after); };
  const std::vector<ReloadOutcome> outcomes = r.reload();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_FALSE(outcomes[0].ok);
  EXPECT_EQ(outcomes[0].version, 1);
  EXPECT_THAT(outcomes[0].error, HasSubstr("version 2 failed to load"));
  EXPECT_EQ(status(r).version, 1);
  EXPECT_EQ(status(r).kind, "classifier");
  EXPECT_EQ(status(r).failed.count(2), 1u);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].failed, (std::vector<int64_t>{2}));
  // latest:2 with a broken version in between: the next older ones fill in.
  publish(7);  // version 3
  ModelRegistry two(root_.string(), {VersionPolicy::parse("latest:2"), "stable"});
  two.reload();
  EXPECT_EQ(status(two).state.serving, (std::vector<int64_t>{1, 3}));
}

TEST_F(ModelRegistryTest, NothingInThePolicyLoadsKeepsWhatServed) {
  publish();
  ModelRegistry r(root_.string());
  r.reload();
  break_version(2);
  write_config(R"({"policy": "specific:2"})");
  r.reload();
  EXPECT_EQ(status(r).version, 1);
  EXPECT_THAT(status(r).error, HasSubstr("version 2 failed to load"));
  write_config("{not json");
  r.reload();
  EXPECT_EQ(status(r).policy, "specific:2");  // the previous configuration stays in force
  EXPECT_THAT(status(r).error, HasSubstr("not JSON"));
}

TEST_F(ModelRegistryTest, LeftoverStagingFoldersAreRemoved) {
  publish();
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const fs::path staging = fs::path(dir()) / (".staging-2-" + std::to_string(child));
  fs::create_directories(staging);
  ModelRegistry r(root_.string());
  EXPECT_EQ(r.remove_abandoned_staging(), (std::vector<std::string>{staging.string()}));
  EXPECT_FALSE(fs::exists(staging));
}

TEST_F(ModelRegistryTest, APublishDuringAReloadWaitsForItAndIsNotReverted) {
  publish();
  ModelRegistry r(root_.string());
  r.reload();
  std::atomic<bool> published{false};
  bool published_inside_reload = true;
  std::thread publisher;
  r.during_reload_for_testing = [&] {
    publisher = std::thread([&] {
      r.publish("classifier-balance", [&](std::shared_ptr<const ServedClassifier> serving) {
        EXPECT_EQ(serving->version, 1);
        return publish(9);
      });
      published = true;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    published_inside_reload = published;
  };
  r.reload();
  publisher.join();
  EXPECT_FALSE(published_inside_reload);
  EXPECT_EQ(status(r).version, 2);
  EXPECT_EQ(r.classifier(Task::kBalance)->version, 2);
}

TEST_F(ModelRegistryTest, ConfigurationChangesAreValidatedDurableAndApplied) {
  publish();
  publish(4);
  ModelRegistry r(root_.string());
  r.reload();
  EXPECT_THROW(r.update_config("classifier-colour", [](VersionConfig&, const auto&) {}), std::out_of_range);
  EXPECT_THROW(r.update_config("../x", [](VersionConfig&, const auto&) {}), std::out_of_range);
  try {
    r.update_config("classifier-balance", [](VersionConfig& c, const auto&) { c.labels["stable"] = 9; });
    ADD_FAILURE() << "a label on a missing version was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("labels[stable]: version 9 is not on disk (versions 1, 2)"));
  }
  const ModelStatus s =
      r.update_config("classifier-balance", [](VersionConfig& c, const auto&) { c.labels["stable"] = 1; });
  EXPECT_EQ(s.version, 1);
  EXPECT_EQ(r.classifier(Task::kBalance)->version, 1);
  ModelRegistry restarted(root_.string());
  restarted.reload();
  EXPECT_EQ(restarted.classifier(Task::kBalance)->version, 1);
  EXPECT_EQ(read_version_config(dir()).labels.at("stable"), 1);
  // A change that serves nothing is refused and leaves the file as it was.
  EXPECT_THROW(r.update_config("classifier-balance",
                               [](VersionConfig& c, const std::vector<int64_t>& on_disk) {
                                 c.labels.clear();
                                 c.unserved = on_disk;
                               }),
               NothingToServe);
  EXPECT_EQ(read_version_config(dir()).labels.at("stable"), 1);
  EXPECT_TRUE(read_version_config(dir()).unserved.empty());
}

}  // namespace
}  // namespace motion::server
