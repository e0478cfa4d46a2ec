// Cross-validation of the evaluation's recognizer over participants, on
// trials whose cell shows as an offset of the hands and the bowl.
#include "core/generate/recognizer_cross_validation.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <stdexcept>

#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

const std::vector<std::string> kWeights = {"heavy", "heavier", "heaviest"};
const std::vector<std::string> kBalances = {"balanced", "unbalanced"};

// `per_cell` trials of each study cell for each of `people` participants:
// noise, plus an offset of the hand and bowl columns that depends on the cell.
std::vector<SynthesisTrial> cell_trials(int people, int per_cell, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0.f, 0.02f);
  std::vector<SynthesisTrial> out;
  for (int p = 0; p < people; ++p) {
    for (int w = 0; w < 3; ++w) {
      for (int b = 0; b < 2; ++b) {
        for (int i = 0; i < per_cell; ++i) {
          SynthesisTrial t;
          t.id = "P" + std::to_string(p) + "-" + std::to_string(out.size());
          t.labels.participant = "P" + std::to_string(10 + p);
          t.labels.weight = kWeights[static_cast<std::size_t>(w)];
          t.labels.balance = kBalances[static_cast<std::size_t>(b)];
          t.labels.strategy = "B";
          t.features = FeatureMatrix(32, 3 * kMarkerCount);
          for (int64_t f = 0; f < 32; ++f) {
            for (int64_t c = 0; c < 3 * kMarkerCount; ++c) {
              const bool signal = c >= 3 * 11;  // hands, toes and bowl
              t.features(f, c) =
                  noise(rng) + (signal ? 0.3f * static_cast<float>(w) - 0.4f * static_cast<float>(b) : 0.f);
            }
          }
          t.duration_s = 2;
          out.push_back(t);
        }
      }
    }
  }
  return out;
}

std::vector<const SynthesisTrial*> pointers(const std::vector<SynthesisTrial>& trials) {
  std::vector<const SynthesisTrial*> out;
  for (const SynthesisTrial& t : trials) out.push_back(&t);
  return out;
}

RecognizerOptions quick() {
  return {.epochs = 4, .augment_copies = 1, .seed = 3, .validation_participants = 1, .patience = 2};
}

TEST(RecognizerCrossValidationTest, EveryParticipantIsScoredInExactlyOneFold) {
  const std::vector<SynthesisTrial> trials = cell_trials(5, 2, 1);
  const RecognizerCrossValidation cv =
      cross_validate_recognizer(pointers(trials), ConditionSchema::study(), quick(), 2);
  ASSERT_EQ(cv.folds.size(), 2u);
  std::multiset<std::string> scored;
  int64_t scored_trials = 0;
  for (const RecognizerFold& f : cv.folds) {
    scored.insert(f.participants.begin(), f.participants.end());
    scored_trials += f.trials;
    EXPECT_GE(f.best_epoch, 1);
    EXPECT_LE(f.best_epoch, 4);
  }
  EXPECT_EQ(scored, (std::multiset<std::string>{"P10", "P11", "P12", "P13", "P14"}));
  EXPECT_EQ(scored_trials, static_cast<int64_t>(trials.size()));
  EXPECT_EQ(cv.field_accuracy.count("weight"), 1u);
  EXPECT_EQ(cv.field_accuracy.count("balance"), 1u);
}

TEST(RecognizerCrossValidationTest, ReadsALearnableCellOnUnseenPeopleAboveChance) {
  const std::vector<SynthesisTrial> trials = cell_trials(4, 8, 2);
  RecognizerOptions o = quick();
  o.augment_copies = 4;
  o.epochs = 20;
  o.patience = 20;
  const RecognizerCrossValidation cv = cross_validate_recognizer(pointers(trials), ConditionSchema::study(), o, 4);
  // Chance is 1/6 for the cell and 1/2 for balance.
  EXPECT_GT(cv.accuracy_mean, 0.5);
  EXPECT_GT(cv.field_accuracy.at("balance"), 0.8);
  double mean = 0;
  for (const RecognizerFold& f : cv.folds) mean += f.accuracy / 4;
  EXPECT_NEAR(cv.accuracy_mean, mean, 1e-12);
}

TEST(RecognizerCrossValidationTest, TheSameSeedGivesTheSameFolds) {
  const std::vector<SynthesisTrial> trials = cell_trials(4, 1, 3);
  const RecognizerCrossValidation a = cross_validate_recognizer(pointers(trials), ConditionSchema::study(), quick(), 2);
  const RecognizerCrossValidation b = cross_validate_recognizer(pointers(trials), ConditionSchema::study(), quick(), 2);
  ASSERT_EQ(a.folds.size(), b.folds.size());
  for (std::size_t k = 0; k < a.folds.size(); ++k) {
    EXPECT_EQ(a.folds[k].participants, b.folds[k].participants);
    EXPECT_EQ(a.folds[k].accuracy, b.folds[k].accuracy);
  }
}

TEST(RecognizerCrossValidationTest, RefusesTooFewParticipantsOrABadFoldCount) {
  const std::vector<SynthesisTrial> two = cell_trials(2, 1, 4);
  EXPECT_THROW(cross_validate_recognizer(pointers(two), ConditionSchema::study(), quick(), 2), std::invalid_argument);
  const std::vector<SynthesisTrial> four = cell_trials(4, 1, 4);
  EXPECT_THROW(cross_validate_recognizer(pointers(four), ConditionSchema::study(), quick(), 1), std::invalid_argument);
  EXPECT_THROW(cross_validate_recognizer(pointers(four), ConditionSchema::study(), quick(), 5), std::invalid_argument);
}

}  // namespace
}  // namespace motion
