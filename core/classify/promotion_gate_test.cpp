// The promotion gate: reference.json parsing, the decision (pass, refuse with
// both figures, force, no reference, trained on the reference seed), the
// serving version found on disk and a refused version stored unserved.
#include "core/classify/promotion_gate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/io/model_repository.h"
#include "tests/support/classifier_fixtures.h"

namespace motion {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

ClassifierModel always(int64_t k) { return testing_support::constant_classifier(Task::kStrategy, k); }

class PromotionGate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("motion_gate_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write_reference(const std::string& text) { std::ofstream(dir_ / kReferenceFileName) << text; }
  // The reference trials, simulated once for the suite.
  static const std::vector<Trial>& trials() {
    static const std::vector<Trial> t = reference_trials({6174, 1, 0.02});
    return t;
  }
  fs::path dir_;
};

TEST_F(PromotionGate, ReadsTheReferenceSetAndRejectsMalformedOnes) {
  EXPECT_FALSE(read_reference_set(dir_.string()));
  write_reference(R"({"simulated": {"seed": 6174, "participants": 2}, "tolerance": 0.05})");
  const ReferenceSet r = *read_reference_set(dir_.string());
  EXPECT_EQ(r.seed, 6174u);
  EXPECT_EQ(r.participants, 2);
  EXPECT_DOUBLE_EQ(r.tolerance, 0.05);
  EXPECT_EQ(r.describe(), "simulated corpus seed 6174 (2 participants)");
  const auto error = [&](const std::string& text) {
    write_reference(text);
    try {
      read_reference_set(dir_.string());
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error("{"), HasSubstr("not JSON"));
  EXPECT_THAT(error(R"({"simulated": {}})"), HasSubstr("simulated.seed"));
  EXPECT_THAT(error(R"({"simulated": {"seed": 1, "participants": 14}})"), HasSubstr("participants: must be 1..13"));
  EXPECT_THAT(error(R"({"simulated": {"seed": 1}, "tolerance": 2})"), HasSubstr("tolerance"));
}

TEST_F(PromotionGate, RefusesAWorseVersionWithBothFiguresAndForceOverrides) {
  write_reference(R"({"simulated": {"seed": 6174, "participants": 1}, "tolerance": 0.02})");
  const ClassifierModel majority = always(4), rare = always(0);  // G (the most common strategy) vs A
  const double good = reference_accuracy(majority, trials());
  const double bad = reference_accuracy(rare, trials());
  ASSERT_GT(good, bad + 0.02);
  GateInput input{dir_.string(), &rare, &majority, 2, std::nullopt, false};
  PromotionDecision d = decide_promotion(input, trials());
  EXPECT_FALSE(d.serve);
  EXPECT_FALSE(d.forced);
  EXPECT_DOUBLE_EQ(d.candidate_accuracy, bad);
  EXPECT_DOUBLE_EQ(d.serving_accuracy, good);
  EXPECT_EQ(d.serving_version, 2);
  EXPECT_THAT(d.reason, HasSubstr("refused"));
  EXPECT_THAT(d.reason, HasSubstr("serving version 2"));
  input.force = true;
  d = decide_promotion(input, trials());
  EXPECT_TRUE(d.serve);
  EXPECT_TRUE(d.forced);
  EXPECT_THAT(d.reason, HasSubstr("by force"));
  // The better one passes; so does an equal one within the tolerance.
  EXPECT_TRUE(decide_promotion({dir_.string(), &majority, &rare, 2, std::nullopt, false}, trials()).serve);
  EXPECT_TRUE(decide_promotion({dir_.string(), &majority, &majority, 2, std::nullopt, false}, trials()).serve);
}

TEST_F(PromotionGate, WithoutAReferenceSetOrTrainedOnItTheVersionIsRefused) {
  const ClassifierModel a = always(4), b = always(4);
  PromotionDecision d = decide_promotion({dir_.string(), &a, &b, 1, std::nullopt, false});
  EXPECT_FALSE(d.serve);
  EXPECT_THAT(d.reason, HasSubstr("no reference evaluation set"));
  write_reference(R"({"simulated": {"seed": 6174, "participants": 1}})");
  d = decide_promotion({dir_.string(), &a, &b, 1, 6174, false});
  EXPECT_FALSE(d.serve);
  EXPECT_THAT(d.reason, HasSubstr("trained on the reference corpus (seed 6174)"));
  // Nothing serving: the first version always serves.
  EXPECT_TRUE(decide_promotion({dir_.string(), &a, nullptr, 0, 6174, false}).serve);
}

TEST_F(PromotionGate, ARefusedVersionIsStoredUnservedAndLabelledCandidate) {
  const ClassifierModel a = always(4);
  PromotionDecision serve;
  serve.serve = true;
  EXPECT_EQ(publish_with_decision(dir_.string(), a.to_checkpoint(), {}, serve), 1);
  EXPECT_EQ(serving_classifier_on_disk(dir_.string())->version, 1);
  PromotionDecision refuse;
  EXPECT_EQ(publish_with_decision(dir_.string(), a.to_checkpoint(), {{"training.log", "x"}}, refuse), 2);
  const VersionConfig config = read_version_config(dir_.string());
  EXPECT_EQ(config.unserved, (std::vector<int64_t>{2}));
  EXPECT_EQ(config.labels.at(kCandidateLabel), 2);
  EXPECT_EQ(serving_classifier_on_disk(dir_.string())->version, 1);  // latest skips the unserved version
  EXPECT_EQ(publish_with_decision(dir_.string(), a.to_checkpoint(), {}, serve), 3);
  EXPECT_EQ(serving_classifier_on_disk(dir_.string())->version, 3);
  // The stable label wins over the newest; a version that does not load is passed over.
  VersionConfig labelled = read_version_config(dir_.string());
  labelled.labels["stable"] = 1;
  write_version_config(dir_.string(), labelled);
  EXPECT_EQ(serving_classifier_on_disk(dir_.string(), VersionPolicy::parse("latest:3"))->version, 1);
  std::ofstream(dir_ / "3" / kModelFileName) << "broken";
  EXPECT_EQ(serving_classifier_on_disk(dir_.string())->version, 1);
  fs::remove_all(dir_ / "1");
  EXPECT_FALSE(serving_classifier_on_disk(dir_.string()));
}

TEST_F(PromotionGate, WhatADeadPublishWroteOfItsVersionIsForgotten) {
  const ClassifierModel a = always(4);
  PromotionDecision serve;
  serve.serve = true;
  EXPECT_EQ(publish_with_decision(dir_.string(), a.to_checkpoint(), {}, serve), 1);
  // A refused publish of version 2 killed after its versions.json write, before the rename.
  VersionConfig dead;
  dead.unserved = {2};
  dead.labels[kCandidateLabel] = 2;
  dead.labels["stable"] = 1;
  write_version_config(dir_.string(), dead);
  EXPECT_EQ(publish_with_decision(dir_.string(), a.to_checkpoint(), {}, serve), 2);
  VersionConfig after = read_version_config(dir_.string());
  EXPECT_TRUE(after.unserved.empty());
  EXPECT_FALSE(after.labels.contains(kCandidateLabel));
  EXPECT_EQ(after.labels.at("stable"), 1);
  // The same left-over before a refused version 3: unserved lists 3 once.
  dead.unserved = {3};
  dead.labels[kCandidateLabel] = 3;
  write_version_config(dir_.string(), dead);
  PromotionDecision refuse;
  EXPECT_EQ(publish_with_decision(dir_.string(), a.to_checkpoint(), {}, refuse), 3);
  after = read_version_config(dir_.string());
  EXPECT_EQ(after.unserved, (std::vector<int64_t>{3}));
  EXPECT_EQ(after.labels.at(kCandidateLabel), 3);
}

}  // namespace
}  // namespace motion
