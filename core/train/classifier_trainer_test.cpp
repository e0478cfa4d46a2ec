// The classifier training loop on a problem the network can learn: the
// class is the sign of a feature's mean, with noise.
#include "core/train/classifier_trainer.h"

#include <gtest/gtest.h>

#include <random>
#include <stop_token>

#include "core/models/classifier.h"

namespace motion {
namespace {

LabelledSequences separable_problem(int64_t n, uint64_t seed) {
  LabelledSequences d;
  d.x = TensorF::empty({n, 32, 48});
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0.f, 1.f);
  for (int64_t i = 0; i < n; ++i) {
    const int64_t label = static_cast<int64_t>(rng() % 2);
    d.labels.push_back(label);
    for (int64_t j = 0; j < 32 * 48; ++j) {
      const bool signal = (j % 48) == 36;  // marker 12 (RHND) x: in the centre cluster
      d.x.data()[i * 32 * 48 + j] = noise(rng) + (signal ? (label ? 1.5f : -1.5f) : 0.f);
    }
  }
  return d;
}

TrainableClassifier trainable(Classifier<float>& c) {
  return {&c, [&c](const TensorF& x, Rng& rng, bool training) { return training ? c.forward(x, rng) : c.forward(x); }};
}

TEST(ClassifierTrainerTest, LearnsAndKeepsTheBestEpoch) {
  Rng init(1);
  Classifier<float> classifier(2, init);
  const LabelledSequences train = separable_problem(256, 2), val = separable_problem(128, 3);
  int reports = 0;
  const ClassifierTrainingResult r = train_classifier(
      trainable(classifier), train, val, {.epochs = 8, .batch_size = 32, .seed = 4}, [&](const TrainingProgress& p) {
        ++reports;
        EXPECT_EQ(p.epochs, 8);
        EXPECT_TRUE(p.metrics.count("val_accuracy"));
      });
  EXPECT_EQ(reports, 8);
  EXPECT_GT(r.best_val_accuracy, 0.9);
  // On return the model holds the best epoch's weights.
  EXPECT_DOUBLE_EQ(score_classifier(trainable(classifier), val).accuracy, r.best_val_accuracy);
  EXPECT_LT(r.history.back().metrics.at("train_loss"), r.history.front().metrics.at("train_loss"));
}

TEST(ClassifierTrainerTest, ChoosingByLossKeepsTheEpochOfTheLowestValidationLoss) {
  Rng init(1);
  Classifier<float> classifier(2, init);
  const LabelledSequences train = separable_problem(128, 2), val = separable_problem(64, 3);
  const ClassifierTrainingResult r = train_classifier(
      trainable(classifier), train, val, {.epochs = 6, .batch_size = 32, .seed = 4, .choose_by = EpochChoice::kLoss});
  ASSERT_EQ(r.history.size(), 6u);
  int lowest = 1;
  for (const TrainingProgress& p : r.history) {
    if (p.metrics.at("val_loss") < r.history[static_cast<std::size_t>(lowest - 1)].metrics.at("val_loss")) {
      lowest = p.epoch;
    }
  }
  EXPECT_EQ(r.best_epoch, lowest);
  EXPECT_DOUBLE_EQ(r.best_val_loss, r.history[static_cast<std::size_t>(lowest - 1)].metrics.at("val_loss"));
  // On return the model holds that epoch's weights.
  EXPECT_NEAR(score_classifier(trainable(classifier), val).loss, r.best_val_loss, 1e-6);
}

TEST(ClassifierTrainerTest, SameSeedSameResult) {
  const LabelledSequences train = separable_problem(64, 5), val = separable_problem(32, 6);
  double losses[2];
  for (double& loss : losses) {
    Rng init(7);
    Classifier<float> classifier(2, init);
    loss = train_classifier(trainable(classifier), train, val, {.epochs = 2, .batch_size = 16, .seed = 8})
               .history.back()
               .metrics.at("train_loss");
  }
  EXPECT_EQ(losses[0], losses[1]);
}

TEST(ClassifierTrainerTest, StopsWhenAsked) {
  Rng init(9);
  Classifier<float> classifier(2, init);
  const LabelledSequences train = separable_problem(64, 10);
  std::stop_source stop;
  const ClassifierTrainingResult r = train_classifier(
      trainable(classifier), train, {}, {.epochs = 100, .batch_size = 16},
      [&](const TrainingProgress& p) {
        if (p.epoch == 2) stop.request_stop();
      },
      stop.get_token());
  EXPECT_EQ(r.epochs_run, 2);  // epoch 3 sees the request before its first batch
  EXPECT_TRUE(r.stopped);
}

TEST(ClassifierTrainerTest, RejectsBadOptions) {
  Rng init(1);
  Classifier<float> classifier(2, init);
  const LabelledSequences train = separable_problem(8, 1);
  EXPECT_THROW(train_classifier(trainable(classifier), train, {}, {.epochs = 0}), std::invalid_argument);
  EXPECT_THROW(train_classifier(trainable(classifier), {}, {}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace motion
