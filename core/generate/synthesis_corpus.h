// The corpus a generator learns from: each trial prepared as for the
// classifier (canonical markers, every marker required, short gaps filled,
// motion window from the bowl's speed; classification_preprocessing.h, with
// its rejections), then synthesis-sampled: 32 frames evenly over the
// window plus the window's duration (sampling.h). Then the split by
// participants, the condition of each trial (its labels and, with scene
// inputs, the scene its motion shows), the augmented and normalised training
// set, and the duration model of the genuine training trials.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/generate/condition_schema.h"
#include "core/generate/generator_model.h"
#include "core/mocap/dataset/augmentation.h"
#include "core/mocap/preprocessing/sampling.h"
#include "core/mocap/trial.h"
#include "core/tensor/tensor.h"
#include "core/train/gan_training_set.h"

namespace motion {

// One corpus trial, synthesis-sampled.
struct SynthesisTrial {
  std::string id;
  TrialLabels labels;
  FeatureMatrix features;  // 32 x 48, metres, evenly over the motion window
  double duration_s = 0;   // of the window
  Eigen::Vector2d rotation_pivot;
};

struct SynthesisCorpus {
  std::vector<SynthesisTrial> trials;
  std::vector<std::string> rejected;  // "<id>: <reason>"
};

// In parallel over the worker threads; `progress(done, total)` one call at a time.
SynthesisCorpus prepare_synthesis_corpus(const std::vector<Trial>& trials,
                                         const std::function<void(std::size_t, std::size_t)>& progress = {});

// Train / held-out trials by participant (leave_participants_out, seeded);
// held_out_participants = 0 keeps every trial for training.
struct SynthesisSplit {
  std::vector<const SynthesisTrial*> train, test;
  std::vector<std::string> held_out;  // participants
};
SynthesisSplit split_synthesis_corpus(const SynthesisCorpus& corpus, int held_out_participants, uint64_t seed);
// The split with the given held-out participants (as stored in a model's provenance).
SynthesisSplit split_synthesis_corpus(const SynthesisCorpus& corpus, const std::vector<std::string>& held_out);

// The condition labels of a motion (32 x 48, metres) of a trial with these
// labels: the schema's fields and, when it has scene inputs, the scene the
// motion shows (measure_scene, the bowl's height from the size label) as text.
ConditionLabels synthesis_condition(const ConditionSchema& schema, const TrialLabels& labels,
                                    const FeatureMatrix& features);

// `base` with the four scene inputs (scene_condition.h), each with the range
// of the training trials' scenes (their 0.5 % to 99.5 % quantiles: a window
// that ends before the bowl is down does not widen it) and, as its default, the median over the
// trials in the study's layout (both tables 0.75 m within 1 cm, the carry
// 0.8-1.2 m; every trial when none is).
ConditionSchema with_scene_inputs(const ConditionSchema& base, const std::vector<const SynthesisTrial*>& train);

// The condition fields a request may leave out: the bowl's size (a property
// of the scene, like the table heights), not the person's task.
const std::vector<std::string>& default_label_fields();
// `base` with each of its default_label_fields defaulting to the training
// trials' most common value (a tie: the one listed first).
ConditionSchema with_label_defaults(const ConditionSchema& base, const std::vector<const SynthesisTrial*>& train);

// The normalised model inputs (x (N, 32, 48), y (N, c) undefined for an
// unconditional schema, each sample's schema cell): augments `trials`
// (options.copies per trial; copies = 1 for none), fits `normalization` on
// the result when it has no statistics yet, normalises.
// Throws std::invalid_argument for a trial whose labels the schema rejects.
GanTrainingSet build_gan_training_set(const std::vector<const SynthesisTrial*>& trials, const ConditionSchema& schema,
                                      const AugmentationOptions& augmentation, uint64_t seed,
                                      FeatureNormalization& normalization);

// The per-cell log-normal duration model of the (genuine) training trials;
// for a schema with scene inputs also its distance term (duration_distance.h)
// on the trials' carry distances, the motion term then fitted on what the
// distance leaves. With `normalization` (the model's), also its motion term
// (duration_regression.h), cross-validated over the trials' participants
// (left inactive with fewer than two participants).
DurationModel fit_duration_model(const std::vector<const SynthesisTrial*>& trials, const ConditionSchema& schema,
                                 const FeatureNormalization* normalization = nullptr);

}  // namespace motion
