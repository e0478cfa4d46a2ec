#include "core/generate/recognizer_cross_validation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <set>
#include <stdexcept>
#include <string>

namespace motion {

namespace {

// The participants of `trials`, shuffled with the seed, dealt round-robin into `folds` groups (each sorted).
std::vector<std::vector<std::string>> deal_participants(const std::vector<const SynthesisTrial*>& trials, int folds,
                                                        uint64_t seed) {
  const std::vector<std::string> people = shuffled_participants(trials, seed);
  if (people.size() < 3) {
    throw std::invalid_argument("cross_validate_recognizer: needs at least 3 participants, the trials have " +
                                std::to_string(people.size()));
  }
  if (folds < 2 || static_cast<std::size_t>(folds) > people.size()) {
    throw std::invalid_argument("cross_validate_recognizer: folds must be 2-" + std::to_string(people.size()) +
                                " (the participants), got " + std::to_string(folds));
  }
  std::vector<std::vector<std::string>> groups(static_cast<std::size_t>(folds));
  for (std::size_t i = 0; i < people.size(); ++i) groups[i % groups.size()].push_back(people[i]);
  for (auto& g : groups) std::sort(g.begin(), g.end());
  return groups;
}

RecognizerFold run_fold(const std::vector<const SynthesisTrial*>& trials, const std::vector<std::string>& scored,
                        const ConditionSchema& schema, const RecognizerOptions& options,
                        const TrainingCallback& progress) {
  std::vector<const SynthesisTrial*> fit, score;
  split_trials_by_participants(trials, std::set<std::string>(scored.begin(), scored.end()), fit, score);
  const MotionRecognizer recognizer = MotionRecognizer::train(fit, schema, options, progress);
  const std::vector<int64_t> predicted = recognizer.predict(trial_features(score));
  const std::vector<int64_t> truth = cells_of(schema, score);
  RecognizerFold fold;
  fold.participants = scored;
  fold.trials = static_cast<int64_t>(score.size());
  fold.best_epoch = recognizer.best_epoch();
  fold.train_accuracy = recognizer.train_accuracy();
  fold.validation_accuracy = recognizer.validation_accuracy();
  fold.accuracy = cell_accuracy(predicted, truth);
  fold.field_accuracy = field_accuracy(schema, predicted, truth);
  return fold;
}

}  // namespace

RecognizerCrossValidation cross_validate_recognizer(const std::vector<const SynthesisTrial*>& trials,
                                                    const ConditionSchema& schema, const RecognizerOptions& options,
                                                    int folds, const TrainingCallback& progress) {
  const std::vector<std::vector<std::string>> groups = deal_participants(trials, folds, derive_seed(options.seed, 11));
  RecognizerCrossValidation cv;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    RecognizerOptions fold_options = options;
    fold_options.seed = derive_seed(options.seed, 12 + k);
    cv.folds.push_back(run_fold(trials, groups[k], schema, fold_options, progress));
  }
  const auto n = static_cast<double>(cv.folds.size());
  for (const RecognizerFold& f : cv.folds) {
    cv.accuracy_mean += f.accuracy / n;
    cv.best_epoch_mean += f.best_epoch / n;
    for (const auto& [field, a] : f.field_accuracy) cv.field_accuracy[field] += a / n;
  }
  double squares = 0;
  for (const RecognizerFold& f : cv.folds) squares += (f.accuracy - cv.accuracy_mean) * (f.accuracy - cv.accuracy_mean);
  cv.accuracy_sd = std::sqrt(squares / n);
  return cv;
}

}  // namespace motion
