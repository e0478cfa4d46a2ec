// How good generated motions are, measured as the motion-generation field
// does (Action2Motion, Guo et al. 2020; ACTOR, Petrovich et al. 2021), plus
// plausibility checks on the marker trajectories themselves.
//
// Feature space: recognizers (motion_recognizer.h) of the schema's cells
// (for the study's schema the 6 classes weight x balance; for an
// unconditional model the study's schema is used), the study's hierarchical
// classifier with a bowl branch, trained with validation and early stopping on
// the real training motions only; their penultimate activations, relu(dense
// 24), are the features (24-d). Every feature-space figure is the mean over
// several recognizer seeds (each seed's figures are kept).
//
//   FID, diversity and multimodality of these features: core/eval/feature_metrics.h
//                  (diversity over 200 random pairs, multimodality over 20
//                  pairs per cell)
//   accuracy       recognizer's cell == the cell the motion was conditioned on
//                  (real motions: their true cell)
//
// Plausibility, on trajectories in metres (rate = frames-1 / duration):
//   rigid distances, bowl-hand and foot sliding: core/eval/motion_plausibility.h;
//   strict impossible motion: strict_plausibility.h (the bowl as a ball,
//     hands, feet, reach; between frames too);
//   impossible motion (the study's Figure 6.10, the bowl passing through the
//     body): in some frame the BOWL marker lies inside the torso box
//     (torso_box.h), the box with its base at the hip centre (mean of the 4
//     waist markers) and its top at the shoulder centre, half-width half the
//     shoulder width along the shoulder line, half-depth half the distance
//     between the front (ASI) and back (PSI) waist-marker pairs, front-back
//     axis orthogonal to the other two. The markers sit on the skin, so the
//     box lies inside the body: a bowl inside it is certainly penetrating.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "core/eval/feature_metrics.h"
#include "core/eval/motion_plausibility.h"
#include "core/eval/strict_plausibility.h"
#include "core/generate/kinematic_metrics.h"
#include "core/generate/motion_recognizer.h"
#include "core/generate/scene_accuracy.h"
#include "core/generate/wgan_trainer.h"

namespace motion {

// The figures of motion_plausibility() and the share of impossible motions
// (the bowl inside the torso box in some frame).
struct PlausibilityStats : MotionPlausibility {
  double impossible_rate = 0;
};
// First frame at which the bowl is inside the torso box, or -1.
int64_t bowl_inside_torso_frame(const Trial& motion);
// Over motions on the canonical markers (any order), each with its frame rate.
PlausibilityStats plausibility(const std::vector<Trial>& motions);

// Feature-space numbers are means over the recognizer seeds
// (GeneratorEvaluation::recognizers has each one).
struct MotionSetMetrics {
  int64_t n = 0;
  double fid_train = 0, fid_test = 0;
  double accuracy = 0;                           // the recognizer's cell == the asked / true cell
  std::map<std::string, double> field_accuracy;  // per schema field (weight, balance): the cell's value right
  double diversity = 0, multimodality = 0;
  PlausibilityStats plausibility;
  StrictPlausibility strict;
};

// One recognizer seed's figures.
struct RecognizerRun {
  uint64_t seed = 0;
  double train_accuracy = 0, validation_accuracy = 0;
  int best_epoch = 0;
  double generated_fid_train = 0, generated_fid_test = 0, generated_accuracy = 0;
  double real_fid_train = 0, real_fid_test = 0, real_accuracy = 0;
  std::map<std::string, double> generated_field_accuracy, real_field_accuracy;
  double generated_diversity = 0, generated_multimodality = 0, real_diversity = 0, real_multimodality = 0;
  double real_train_diversity = 0, real_train_multimodality = 0;
  // Read on the real training motions (the people the generator learned; the
  // recognizer trained on all but its validation participants among them).
  double real_train_accuracy = 0;
  std::map<std::string, double> real_train_field_accuracy;
  double fid_matched = 0, fid_matched_floor = 0;
};

// Memorisation: per motion, the distance to its nearest real training motion
// (genuine trials, not augmented), in the model's normalised units as the
// root mean square over the 32 x 48 values; for generated motions and, as
// the reference, for real unseen (held-out) motions. A generator that copies
// its training set has generated distances well below the real ones.
struct MemorisationStats {
  int64_t generated = 0, real = 0;
  double generated_median = 0, real_median = 0;
  double generated_mean = 0, real_mean = 0;
  // Share of generated motions nearer to a training motion than the real
  // unseen motions' 5th percentile distance.
  double generated_below_real_p5 = 0;
};
// Nearest-neighbour RMS distances of each of `queries` to `references`
// (rows: flattened motions of equal size).
std::vector<double> nearest_neighbour_distances(const Eigen::MatrixXf& queries, const Eigen::MatrixXf& references);

struct GeneratorEvaluationOptions {
  int64_t count = 1000;  // generated motions
  uint64_t seed = 1;     // generation, pairs
  // Latent truncation of the generated motions (generator_model.h); unset:
  // the model's default, the one it serves with.
  std::optional<double> truncation;
  int diversity_pairs = 200;
  int multimodality_pairs = 20;
  RecognizerOptions recognizer;  // its seed is the first of recognizer_seeds derived seeds
  int recognizer_seeds = 3;
  // The condition fields the recognizer tells apart (recognizer_schema); empty: the model's.
  std::vector<std::string> recognizer_fields;
};

// generated: `count` motions conditioned on the labels (and, for a generator
// with scene inputs, the scenes) of randomly drawn training trials (so the
// label mix is the training set's); fid_train / fid_test
// against the real training / held-out motions (fid_test NaN without held-out).
// real: the held-out real motions in place of the generated ones; its
// fid_train is FID(held-out, train) and its fid_test the FID between two
// halves of the held-out set (a noise floor; NaN under 4 motions).
// Unconditional models get NaN accuracy and multimodality for `generated`.
// Size-matched FID: with N the number of held-out motions, a reference set
// of N training motions (drawn with the seed); fid_matched is FID(the first N
// generated, reference) and fid_matched_floor FID(held-out, reference): the
// same sample sizes on both sides, so the floor is the generated figure's
// real counterpart. NaN under 2 held-out motions.
// Every feature-space number is averaged over recognizer_seeds recognizers
// (motion_recognizer.h), each trained on the training trials only.
// Durations. On the held-out real trials: the RMSE of the model's expected
// log-duration against the true one, with its motion term (when it has one)
// and with its cell means alone. For both sets: the mean duration (s) and the
// standard deviation of log-duration. NaN without held-out trials.
struct DurationMetrics {
  double rmse_log = 0, rmse_log_cell_only = 0;
  double generated_mean_s = 0, generated_std_log = 0;
  double real_mean_s = 0, real_std_log = 0;
  bool motion_term = false;
};

struct GeneratorEvaluation {
  MotionSetMetrics generated, real;
  // Diversity and multimodality of the real training motions (the set the
  // generator learned; many more people than the held-out set), the same way.
  double real_train_diversity = 0, real_train_multimodality = 0;
  // Recognition of the real training motions' cells (mean over the
  // recognizers): how readable the people the generator imitates are to a
  // recognizer that trained on them, beside `real` (people it did not).
  double real_train_accuracy = 0;
  std::map<std::string, double> real_train_field_accuracy;
  DurationMetrics durations;
  double recognizer_train_accuracy = 0;  // mean over the recognizers
  std::vector<std::string> recognizer_classes;
  std::vector<RecognizerRun> recognizers;
  double fid_matched = 0, fid_matched_floor = 0;  // means over the recognizers
  int64_t matched_n = 0;
  MemorisationStats memorisation;
  // The same against the augmented training set as the generator saw it
  // (training_set_of; generated = 0 when the provenance cannot rebuild it).
  MemorisationStats memorisation_augmented;
  // FID in the kinematic feature space (kinematic_metrics.h), and what weight
  // does to the body in the generated and in the real training motions.
  KinematicFid kinematic;
  WeightEffects weight_generated, weight_real_train;
  // Whether the feet travel with the body (kinematic_metrics.h): the
  // generated, the real training and the held-out real motions.
  Stepping stepping_generated, stepping_real_train, stepping_held_out;
  int64_t train_trials = 0, test_trials = 0;
  // For a generator with scene inputs (scene_accuracy.h): the generated
  // motions against the training trials' scenes they were asked for, and one
  // motion per held-out trial against its scene (n = 0 otherwise);
  // kGridMotionsPerCell motions per held-out grid scene and cell
  // (scene_grid_errors); and, for a model with the bowl-end warp, the
  // held-out requests again with the warp off: the network's own error.
  SceneErrorStats scene_train, scene_held_out, scene_grid, scene_held_out_network;
};
inline constexpr int kGridMotionsPerCell = 4;
GeneratorEvaluation evaluate_generator(const GeneratorModel& model, const SynthesisSplit& split,
                                       const GeneratorEvaluationOptions& options,
                                       const TrainingCallback& recognizer_progress = {});

}  // namespace motion
