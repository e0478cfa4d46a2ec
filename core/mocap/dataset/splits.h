// Training / validation splits and class balancing (report chapters 5.3 and
// 5.5), on index lists: `indices` are positions in a per-trial labels vector
// (e.g. Dataset::entries() order), so the same functions serve any task.
//
// The study's tasks (5.1, 5.5):
//   - weight: heavy vs heaviest only; the majority (heaviest) is randomly
//     down-sampled until both classes are equal (436 trials), then 50 are
//     drawn for validation; "both the training and validation set are
//     balanced", so study_split draws them stratified (25 + 25);
//   - balance: all trials, 100 drawn at random for validation;
//   - strategy: the five most frequent strategies A, B, C, D, G (723 trials),
//     100 drawn at random for validation.
// Besides the study's random split, leave_participants_out holds out every
// trial of k participants (seeded choice or an explicit list), the honest test
// of generalisation to new people.
//
// Every random choice uses the portable draws of random_draws.h with the given
// seed, so a seed gives the same split everywhere. Returned index lists are
// sorted ascending.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mocap/trial.h"

namespace motion {

enum class Task { kWeight, kBalance, kStrategy };

// 50, 100, 100.
std::size_t study_validation_size(Task task);
// Class names in class-index order: {heavy, heaviest}, {balanced, unbalanced}, {A, B, C, D, G}.
const std::vector<std::string>& task_classes(Task task);
// The trial's class label for the task ("" when the trial is not part of it).
std::string task_label(Task task, const TrialLabels& labels);
// Index into task_classes, or -1 when the trial is not part of the task.
int task_class_index(Task task, const TrialLabels& labels);
// Positions of the trials that take part in the task.
std::vector<std::size_t> task_indices(Task task, const std::vector<TrialLabels>& labels);

struct Split {
  std::vector<std::size_t> train;
  std::vector<std::size_t> validation;
};

// `validation_size` of `indices` drawn uniformly for validation, the rest train.
Split random_validation_split(const std::vector<std::size_t>& indices, std::size_t validation_size, uint64_t seed);

// Like random_validation_split, but each class (labels[i]) contributes in
// proportion to its share of `indices` (largest remainder; ties to the class
// that comes first in sorted order), so balanced input gives a balanced split.
Split stratified_validation_split(const std::vector<std::string>& labels, const std::vector<std::size_t>& indices,
                                  std::size_t validation_size, uint64_t seed);

// Every trial of the `held_out` participants (participants[i] per trial) is
// validation, the rest train. Throws when a listed participant has no trial.
Split leave_participants_out(const std::vector<std::string>& participants, const std::vector<std::size_t>& indices,
                             const std::vector<std::string>& held_out);
// k participants, chosen with the seed among those of `indices`; `chosen`
// receives them (sorted) when given.
Split leave_participants_out(const std::vector<std::string>& participants, const std::vector<std::size_t>& indices,
                             std::size_t k, uint64_t seed, std::vector<std::string>* chosen = nullptr);

// Random down-sampling of the larger classes: keeps, of every class present in
// `indices`, as many trials as the smallest class has (for the weight task:
// drops random heaviest trials until heavy and heaviest are equal).
std::vector<std::size_t> downsample_majority(const std::vector<std::string>& labels,
                                             const std::vector<std::size_t>& indices, uint64_t seed);

// The study's split for a task: eligible trials (task_indices), down-sampled
// for the weight task, then study_validation_size(task) validation trials
// (stratified for weight, uniform otherwise). The seed drives both steps.
Split study_split(Task task, const std::vector<TrialLabels>& labels, uint64_t seed);

}  // namespace motion
