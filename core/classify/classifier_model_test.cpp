// The shipped classifier bundle: checkpoint round trip (weights, classes,
// normalisation, preprocessing, provenance), classification of raw trials
// at any rate and with lab marker names, and clear errors for bad input.
#include "core/classify/classifier_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "core/io/model_repository.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "core/ops/gemm_invariant.h"

namespace motion {
namespace {

using ::testing::HasSubstr;

ClassifierModel fitted_model(Task task = Task::kBalance) {
  ClassifierModel model(task, ClassifierArchitecture::kHierarchical, 3);
  const PreparedSequence p = prepare_for_classification(make_synthetic_carry(), model.preprocessing);
  model.normalization = FeatureNormalization::fit({p.features, p.features * 1.01f});
  model.provenance["corpus"] = "test";
  return model;
}

TEST(ClassifierModelTest, CheckpointRoundTripKeepsEverything) {
  ClassifierModel model = fitted_model();
  model.preprocessing.gaps.max_gap_s = 0.3;
  const ClassifierModel loaded = ClassifierModel::from_checkpoint(model.to_checkpoint(), "memory");
  EXPECT_EQ(loaded.task(), Task::kBalance);
  EXPECT_EQ(loaded.classes(), (std::vector<std::string>{"balanced", "unbalanced"}));
  EXPECT_EQ(loaded.normalization, model.normalization);
  EXPECT_EQ(loaded.preprocessing.gaps.max_gap_s, 0.3);
  EXPECT_EQ(loaded.provenance.at("corpus"), "test");
  const Trial trial = make_synthetic_carry();
  EXPECT_EQ(loaded.classify_trial(trial).probabilities, model.classify_trial(trial).probabilities);
  EXPECT_EQ(loaded.preprocessing.point_set, PointSet::kMarkers);
  EXPECT_EQ(model.to_checkpoint().metadata.count("preprocessing.point_set"), 0u);  // markers' checkpoints unchanged

  model.preprocessing.point_set = PointSet::kMediaPipePose;
  Checkpoint tracker = model.to_checkpoint();
  EXPECT_EQ(ClassifierModel::from_checkpoint(tracker, "memory").preprocessing.point_set, PointSet::kMediaPipePose);
  tracker.metadata["preprocessing.point_set"] = "openpose";
  EXPECT_THROW(ClassifierModel::from_checkpoint(tracker, "memory"), std::exception);
}

// With the batch-invariant GEMM a window classified among many gets the bits it gets alone.
TEST(ClassifierModelTest, AWindowInABatchIsBitIdenticalToItAloneWithTheBatchInvariantGemm) {
  const ClassifierModel model = fitted_model(Task::kStrategy);
  std::vector<FeatureMatrix> windows;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    SyntheticCarryOptions o;
    o.seed = seed;
    o.noise_m = 0.02;
    windows.push_back(prepare_for_classification(make_synthetic_carry(o), model.preprocessing).features);
  }
  const BatchInvariantGemm invariant;
  const std::vector<std::vector<double>> batched = model.window_probabilities(windows);
  ASSERT_EQ(batched.size(), windows.size());
  for (std::size_t i = 0; i < windows.size(); ++i) {
    EXPECT_EQ(model.window_probabilities({windows[i]}).front(), batched[i]) << "window " << i;
    EXPECT_EQ(model.classify_features(windows[i]).probabilities, batched[i]) << "window " << i;
  }
}

TEST(ClassifierModelTest, ProbabilitiesSumToOneAndLabelIsTheArgmax) {
  const ClassifierModel model = fitted_model(Task::kStrategy);
  const Classification c = model.classify_trial(make_synthetic_carry());
  ASSERT_EQ(c.probabilities.size(), 5u);
  double sum = 0;
  for (double p : c.probabilities) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-6);
  const auto best = std::max_element(c.probabilities.begin(), c.probabilities.end()) - c.probabilities.begin();
  EXPECT_EQ(c.label, c.classes[static_cast<std::size_t>(best)]);
}

TEST(ClassifierModelTest, SameMotionAtAnotherRateGetsNearlyTheSameAnswer) {
  const ClassifierModel model = fitted_model();
  SyntheticCarryOptions slow_rate;
  slow_rate.rate_hz = 100;
  SyntheticCarryOptions fast_rate;
  fast_rate.rate_hz = 240;
  const double a = model.classify_trial(make_synthetic_carry(slow_rate)).probabilities[0];
  const double b = model.classify_trial(make_synthetic_carry(fast_rate)).probabilities[0];
  EXPECT_NEAR(a, b, 0.05);
}

TEST(ClassifierModelTest, LabMarkerNamesMapThroughAliases) {
  const ClassifierModel model = fitted_model();
  Trial lab = make_synthetic_carry();
  for (auto& name : lab.marker_names) name = "P07:" + (name == "RHND" ? std::string("RHAND") : name);
  EXPECT_THROW(model.classify_trial(lab), RejectedTrial);  // RHND missing without the alias
  const Classification c = model.classify_trial(lab, {{"RHAND", "RHND"}});
  EXPECT_EQ(c.probabilities, model.classify_trial(make_synthetic_carry()).probabilities);
}

TEST(ClassifierModelTest, TrialWithoutMotionIsRejectedClearly) {
  const ClassifierModel model = fitted_model();
  SyntheticCarryOptions still;
  still.bowl_end = still.bowl_start;
  still.lift_m = 0;
  try {
    model.classify_trial(make_synthetic_carry(still));
    FAIL() << "classified a trial in which nothing moves";
  } catch (const NoMotionError& e) {
    EXPECT_THAT(e.what(), HasSubstr("synthetic"));
  }
}

TEST(ClassifierModelTest, WrongCheckpointsAreRejected) {
  Checkpoint c = fitted_model().to_checkpoint();
  Checkpoint other_kind = c;
  other_kind.metadata["model.kind"] = "generator";
  EXPECT_THROW(ClassifierModel::from_checkpoint(other_kind, "x"), CheckpointError);
  Checkpoint bad_classes = c;
  bad_classes.metadata["classifier.classes"] = "light,heavy";
  EXPECT_THROW(ClassifierModel::from_checkpoint(bad_classes, "x"), CheckpointError);
  Checkpoint missing_tensor = c;
  missing_tensor.tensors.pop_back();
  EXPECT_THROW(ClassifierModel::from_checkpoint(missing_tensor, "x"), CheckpointError);
  Checkpoint bad_normalisation = c;
  bad_normalisation.metadata.erase("normalization.mean");
  EXPECT_THROW(ClassifierModel::from_checkpoint(bad_normalisation, "x"), std::exception);
}

TEST(ModelRepositoryTest, PublishesVersionsAndResolvesTheLatest) {
  const std::string dir = std::filesystem::temp_directory_path() / ("motion_repo_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const Checkpoint c = fitted_model().to_checkpoint();
  EXPECT_THROW(resolve_model_path(dir), std::runtime_error);
  EXPECT_EQ(publish_model_version(dir, c, {{"training.log", "log"}}), 1);
  EXPECT_EQ(publish_model_version(dir, c), 2);
  EXPECT_EQ(model_versions(dir), (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(resolve_model_path(dir), dir + "/2/model.ckpt");
  EXPECT_EQ(resolve_model_path(dir + "/1/model.ckpt"), dir + "/1/model.ckpt");
  EXPECT_TRUE(std::filesystem::exists(dir + "/1/training.log"));
  EXPECT_NO_THROW(ClassifierModel::load(resolve_model_path(dir)));
  std::filesystem::remove_all(dir);
}

// Features of 3e38 gave probabilities (nan, nan) and the label of the first class.
TEST(ClassifierModelTest, NonFiniteNetworkOutputIsAnErrorNeverALabel) {
  const ClassifierModel model = fitted_model();
  FeatureMatrix huge(32, 48);
  huge.setConstant(3e38f);
  EXPECT_THROW(model.classify_features(huge), NonFiniteOutputError);
  FeatureMatrix fine(32, 48);
  fine.setConstant(0.5f);
  EXPECT_NO_THROW(model.classify_features(fine));
}

}  // namespace
}  // namespace motion
