#include "core/classify/classifier_run.h"

#include <stdexcept>

#include "core/parallel/map_keeping_rejections.h"

namespace motion {

PreparedCorpus prepare_corpus(const std::vector<Trial>& trials, const ClassificationPreprocessing& preprocessing,
                              const std::function<void(std::size_t, std::size_t)>& progress) {
  auto r = map_keeping_rejections<PreparedTrial>(
      trials,
      [&preprocessing](const Trial& t) {
        const PreparedSequence p = prepare_for_classification(t, preprocessing);
        return PreparedTrial{t.id, t.labels, p.features, rotation_pivot(p.canonical)};
      },
      progress);
  return PreparedCorpus{std::move(r.kept), std::move(r.rejected)};
}

LabelledSequences labelled_sequences(const std::vector<const PreparedTrial*>& trials, Task task,
                                     const FeatureNormalization& normalization) {
  LabelledSequences out;
  std::vector<FeatureMatrix> features;
  for (const PreparedTrial* t : trials) {
    const int c = task_class_index(task, t->labels);
    if (c < 0) throw std::invalid_argument("trial '" + t->id + "' has no class for task " + to_string(task));
    features.push_back(t->features);
    out.labels.push_back(c);
  }
  if (!features.empty()) out.x = normalized_batch(features, normalization);
  return out;
}

ClassifierRunResult run_classifier(const PreparedCorpus& corpus, const ClassifierRunOptions& options,
                                   const TrainingCallback& progress, std::stop_token stop) {
  std::vector<TrialLabels> labels;
  std::vector<std::string> participants;
  for (const auto& t : corpus.trials) {
    labels.push_back(t.labels);
    participants.push_back(t.labels.participant);
  }
  Split split;
  std::vector<std::string> held_out;
  if (options.split == SplitKind::kStudyRandom) {
    split = study_split(options.task, labels, options.split_seed);
  } else {
    if (options.held_out_participants < 1) {
      throw std::invalid_argument("run_classifier: held_out_participants must be >= 1 (got " +
                                  std::to_string(options.held_out_participants) + ")");
    }
    std::vector<std::size_t> indices = task_indices(options.task, labels);
    if (options.task == Task::kWeight) {
      std::vector<std::string> names(labels.size());
      for (std::size_t i = 0; i < labels.size(); ++i) names[i] = task_label(options.task, labels[i]);
      indices = downsample_majority(names, indices, options.split_seed);
    }
    split = leave_participants_out(participants, indices, static_cast<std::size_t>(options.held_out_participants),
                                   options.split_seed, &held_out);
  }
  if (split.train.empty()) throw std::invalid_argument("run_classifier: no training trials for this task");

  // Augment the training split (sampled windows, rotation about each trial's
  // bowl start), then fit the normalisation on what the network will see.
  std::vector<FeatureMatrix> train_features;
  std::vector<int64_t> train_labels;
  for (std::size_t k = 0; k < split.train.size(); ++k) {
    const PreparedTrial& t = corpus.trials[split.train[k]];
    const int c = task_class_index(options.task, t.labels);
    if (!options.augment) {
      train_features.push_back(t.features);
      train_labels.push_back(c);
      continue;
    }
    const Trial window = from_feature_matrix(t.features, 1.0 / kClassificationStepS, t.id);
    Rng rng(options.augmentation_seed * 0x9E3779B97F4A7C15ull + split.train[k]);
    const AugmentationOptions& a = options.augmentation;
    for (int copy = 0; copy < a.copies; ++copy) {
      const AugmentationParams params = draw_augmentation(rng, a);
      if (copy == 0 && a.keep_original) {
        train_features.push_back(t.features);
      } else {
        train_features.push_back(to_feature_matrix(apply_augmentation(window, params, t.rotation_pivot)));
      }
      train_labels.push_back(c);
    }
  }

  ClassifierRunResult result{ClassifierModel(options.task, options.architecture, options.init_seed, options.dropout),
                             {},
                             {},
                             split.train.size(),
                             train_features.size(),
                             split.validation.size(),
                             held_out};
  ClassifierModel& model = result.model;
  model.normalization = FeatureNormalization::fit(train_features);
  LabelledSequences train;
  train.x = normalized_batch(train_features, model.normalization);
  train.labels = train_labels;
  std::vector<const PreparedTrial*> validation_trials;
  for (std::size_t i : split.validation) validation_trials.push_back(&corpus.trials[i]);
  const LabelledSequences validation = labelled_sequences(validation_trials, options.task, model.normalization);

  result.training = train_classifier(model.trainable(), train, validation, options.training, progress, stop);
  if (validation.size() > 0) {
    const ClassifierScore score = score_classifier(model.trainable(), validation);
    result.validation =
        classification_metrics(validation.labels, score.predictions, static_cast<int64_t>(model.classes().size()));
  }
  model.provenance["task"] = to_string(options.task);
  model.provenance["architecture"] = to_string(options.architecture);
  model.provenance["split"] = options.split == SplitKind::kStudyRandom ? "study-random" : "leave-participants-out";
  model.provenance["split_seed"] = std::to_string(options.split_seed);
  model.provenance["train_trials"] = std::to_string(result.train_trials);
  model.provenance["train_samples"] = std::to_string(result.train_samples);
  model.provenance["validation_trials"] = std::to_string(result.validation_trials);
  model.provenance["epochs_run"] = std::to_string(result.training.epochs_run);
  model.provenance["best_epoch"] = std::to_string(result.training.best_epoch);
  model.provenance["validation_accuracy"] = std::to_string(result.validation.accuracy);
  model.provenance["augmentation"] = options.augment ? std::to_string(options.augmentation.copies) + "x" : "none";
  return result;
}

}  // namespace motion
