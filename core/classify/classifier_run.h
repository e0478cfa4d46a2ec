// One complete classifier experiment, as the study ran it (chapter 5.5) and
// as the CLI, the evaluation and the server's Train endpoint call it:
// prepared trials -> task subset -> split (the study's random validation
// split, or leave-k-participants-out) -> augmentation of the training split
// -> z-score statistics from the augmented training split -> training with
// the best validation epoch kept -> metrics on the validation split.
#pragma once

#include <functional>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "core/classify/classifier_model.h"
#include "core/eval/classification_metrics.h"
#include "core/mocap/dataset/augmentation.h"

namespace motion {

// A trial after preprocessing (classification_preprocessing.h).
struct PreparedTrial {
  std::string id;
  TrialLabels labels;
  FeatureMatrix features;          // 32 x 48, metres
  Eigen::Vector2d rotation_pivot;  // the bowl's start position (x, y) in the raw trial
};

struct PreparedCorpus {
  std::vector<PreparedTrial> trials;
  std::vector<std::string> rejected;  // "<id>: <reason>" for trials that could not be prepared
};

// Runs prepare_for_classification on every trial (in parallel over the worker
// threads); trials that fail are listed in `rejected`, as the study dropped them.
PreparedCorpus prepare_corpus(const std::vector<Trial>& trials, const ClassificationPreprocessing& preprocessing,
                              const std::function<void(std::size_t, std::size_t)>& progress = {});

enum class SplitKind { kStudyRandom, kLeaveParticipantsOut };

struct ClassifierRunOptions {
  Task task = Task::kWeight;
  ClassifierArchitecture architecture = ClassifierArchitecture::kHierarchical;
  SplitKind split = SplitKind::kStudyRandom;
  int held_out_participants = 3;  // for kLeaveParticipantsOut
  uint64_t split_seed = 1;
  bool augment = true;
  AugmentationOptions augmentation = AugmentationOptions::classification();
  uint64_t augmentation_seed = 1;
  uint64_t init_seed = 1;
  float dropout = 0.5f;
  ClassifierTrainingOptions training;
};

struct ClassifierRunResult {
  ClassifierModel model;
  ClassifierTrainingResult training;
  ClassificationMetrics validation;  // of the kept weights
  std::size_t train_trials = 0, train_samples = 0, validation_trials = 0;
  std::vector<std::string> held_out;  // participants, for kLeaveParticipantsOut
};

ClassifierRunResult run_classifier(const PreparedCorpus& corpus, const ClassifierRunOptions& options,
                                   const TrainingCallback& progress = {}, std::stop_token stop = {});

// Features of `trials` normalised for `model` (N, 32, 48) and their class indices.
LabelledSequences labelled_sequences(const std::vector<const PreparedTrial*>& trials, Task task,
                                     const FeatureNormalization& normalization);

}  // namespace motion
