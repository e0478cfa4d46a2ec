// How well the generator evaluation's recognizer (motion_recognizer.h) reads
// condition cells on people it has not seen, measured on the generator's
// training participants only: the participants are dealt into folds (with
// the seed); each fold's recognizer trains on the other folds' trials (with
// its own validation participants and early stopping, as in the evaluation)
// and is scored on the fold's trials. Settings of the recognizer (patience,
// learning rate, the figure that picks its epoch) are chosen on this, so the
// evaluation's unseen participants take no part in choosing them.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/generate/motion_recognizer.h"

namespace motion {

struct RecognizerFold {
  std::vector<std::string> participants;  // scored on these
  int64_t trials = 0;                     // theirs
  int best_epoch = 0;
  double train_accuracy = 0, validation_accuracy = 0;  // the recognizer's own (its training participants)
  double accuracy = 0;                                 // cells, on the fold's trials
  std::map<std::string, double> field_accuracy;        // per schema field, on the fold's trials
};

struct RecognizerCrossValidation {
  std::vector<RecognizerFold> folds;
  double accuracy_mean = 0, accuracy_sd = 0;     // over folds (population sd)
  std::map<std::string, double> field_accuracy;  // mean over folds
  double best_epoch_mean = 0;
};

// `folds` (2 .. the number of participants) folds of whole participants.
// Throws std::invalid_argument for fewer than 3 participants (a fold, and
// at least two to train and stop on) or a fold count out of range.
RecognizerCrossValidation cross_validate_recognizer(const std::vector<const SynthesisTrial*>& trials,
                                                    const ConditionSchema& schema, const RecognizerOptions& options,
                                                    int folds, const TrainingCallback& progress = {});

}  // namespace motion
