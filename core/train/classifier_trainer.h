// The classifier training loop (study chapter 5.5): Adam on softmax
// cross-entropy over shuffled mini-batches, validation after every epoch,
// the weights of the best validation epoch kept (best accuracy, ties broken
// by lower validation loss). The same loop trains the hierarchical CNN and
// the LSTM baseline, for the CLI and the server's Train endpoint. With
// `choose_by = kLoss` the best epoch is the one of the lowest validation loss.
#pragma once

#include <cstdint>
#include <functional>
#include <stop_token>
#include <vector>

#include "core/nn/module.h"
#include "core/train/training_progress.h"

namespace motion {

// Model inputs (N, 32, 48) in normalised units and class indices.
struct LabelledSequences {
  TensorF x;
  std::vector<int64_t> labels;
  int64_t size() const { return static_cast<int64_t>(labels.size()); }
};

// Selects rows of a LabelledSequences.
LabelledSequences select_rows(const LabelledSequences& data, const std::vector<int64_t>& rows);

// Which validation figure picks the best epoch (and resets the patience).
enum class EpochChoice { kAccuracy, kLoss };

struct ClassifierTrainingOptions {
  int epochs = 400;  // the study's maximum
  int64_t batch_size = 64;
  double learning_rate = 1e-3;
  double beta1 = 0.9, beta2 = 0.999;
  uint64_t seed = 1;  // shuffling and dropout
  int patience = 0;   // stop after this many epochs without improvement (0: never)
  EpochChoice choose_by = EpochChoice::kAccuracy;
};

// The network being trained: its parameters (through Module) and a forward
// pass that applies dropout from `rng` when `training`.
struct TrainableClassifier {
  Module<float>* module = nullptr;
  std::function<TensorF(const TensorF& x, Rng& rng, bool training)> forward;
};

struct ClassifierTrainingResult {
  int epochs_run = 0;
  int best_epoch = 0;
  double best_val_accuracy = 0;
  double best_val_loss = 0;
  bool stopped = false;  // a stop was requested
  std::vector<TrainingProgress> history;
};

// Trains `model` in place; on return it holds the best epoch's weights.
// `validation` may be empty (then the last epoch is kept). Reports after
// every epoch; checks `stop` between batches and returns early (with the best
// weights so far) when it is requested. `on_improved` runs when a new best
// is reached (e.g. to write a checkpoint atomically).
ClassifierTrainingResult train_classifier(TrainableClassifier model, const LabelledSequences& train,
                                          const LabelledSequences& validation, const ClassifierTrainingOptions& options,
                                          const TrainingCallback& progress = {}, std::stop_token stop = {},
                                          const std::function<void(const TrainingProgress&)>& on_improved = {});

// Loss and accuracy of `model` (eval mode) on `data`, in batches.
struct ClassifierScore {
  double loss = 0;
  double accuracy = 0;
  std::vector<int64_t> predictions;
};
ClassifierScore score_classifier(const TrainableClassifier& model, const LabelledSequences& data,
                                 int64_t batch_size = 256);

}  // namespace motion
