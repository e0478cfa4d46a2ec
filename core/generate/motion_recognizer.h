// The generator evaluation's feature extractor and judge (generator_metrics.h):
// a recognizer of condition cells trained on real motions.
//
// Network: the study's hierarchical classifier (core/models/classifier.h)
// with its bowl branch (LHND RHND BOWL), so it sees all 16 markers; one class
// per cell of the schema. Its penultimate activations, relu(dense 24), are the
// features.
// Training: on real synthesis-sampled trials, augmented (classification
// augmentation). With validation_participants > 0 that many participants'
// trials (at most all but one participant; none when the trials have one)
// (chosen with the seed among the given trials' participants) are kept out
// for validation and early stopping (patience epochs without a better
// validation loss; the best epoch's weights are kept); the given trials are
// the generator's training participants only, so nothing of the evaluation's
// unseen participants is looked at.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <stop_token>
#include <string>
#include <vector>

#include "core/generate/wgan_trainer.h"
#include "core/models/classifier.h"
#include "core/train/classifier_trainer.h"

namespace motion {

struct RecognizerOptions {
  int epochs = 60;  // at most
  int augment_copies = 10;
  uint64_t seed = 1;
  int validation_participants = 2;  // 0: train on every trial for `epochs`
  int patience = 10;
  double learning_rate = 1e-3;  // Adam
  EpochChoice choose_by = EpochChoice::kAccuracy;
};

class MotionRecognizer {
 public:
  // Trains on real synthesis-sampled trials (their cells of `schema`).
  static MotionRecognizer train(const std::vector<const SynthesisTrial*>& trials, const ConditionSchema& schema,
                                const RecognizerOptions& options, const TrainingCallback& progress = {},
                                std::stop_token stop = {});
  const ConditionSchema& schema() const { return schema_; }
  double train_accuracy() const { return train_accuracy_; }
  double validation_accuracy() const { return validation_accuracy_; }  // NaN without validation
  int best_epoch() const { return best_epoch_; }
  // Features (N, 24) and predicted cells of 32 x 48 motions in metres.
  Eigen::MatrixXd features(const std::vector<FeatureMatrix>& motions) const;
  std::vector<int64_t> predict(const std::vector<FeatureMatrix>& motions) const;

 private:
  MotionRecognizer(ConditionSchema schema, uint64_t seed);
  ConditionSchema schema_;
  std::shared_ptr<Classifier<float>> net_;
  FeatureNormalization normalization_;
  double train_accuracy_ = 0, validation_accuracy_ = 0;
  int best_epoch_ = 0;
};

// The participants of `trials`, each once, sorted and then shuffled with the seed.
std::vector<std::string> shuffled_participants(const std::vector<const SynthesisTrial*>& trials, uint64_t seed);
// Appends the trials of the `held` participants to `of_held`, the others to `rest`, in order.
void split_trials_by_participants(const std::vector<const SynthesisTrial*>& trials, const std::set<std::string>& held,
                                  std::vector<const SynthesisTrial*>& rest,
                                  std::vector<const SynthesisTrial*>& of_held);
// The schema a recognizer of `model`'s motions reads: the model's, or the
// study's for an unconditional model; with `fields`, those condition fields
// (of the model's schema, each with the model's values), e.g. weight and
// balance to read a model conditioned on the size too through the study's
// six cells. Throws std::invalid_argument for a field the model has not.
ConditionSchema recognizer_schema(const GeneratorModel& model, const std::vector<std::string>& fields = {});
// The trials' 32 x 48 motions.
std::vector<FeatureMatrix> trial_features(const std::vector<const SynthesisTrial*>& trials);
// The schema cell of each trial's labels.
std::vector<int64_t> cells_of(const ConditionSchema& schema, const std::vector<const SynthesisTrial*>& trials);
// The share of `predicted` cells equal to `truth` (NaN when empty).
double cell_accuracy(const std::vector<int64_t>& predicted, const std::vector<int64_t>& truth);
// Per schema field: how often the predicted cell has the true cell's value.
std::map<std::string, double> field_accuracy(const ConditionSchema& schema, const std::vector<int64_t>& predicted,
                                             const std::vector<int64_t>& truth);

}  // namespace motion
