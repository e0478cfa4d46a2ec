// How good generated motions are, measured as the motion-generation field
// does (Action2Motion, Guo et al. 2020; ACTOR, Petrovich et al. 2021), plus
// plausibility checks on the marker trajectories themselves.
//
// Feature space: a recognizer, the study's hierarchical classifier
// (core/models/classifier.h) trained on real synthesis-sampled training
// motions (augmented) to recognise the schema's cells (for the study's schema
// the 6 classes weight x balance; for an unconditional model the study's
// schema is used). Its penultimate activations, relu(dense 24), are the
// features (24-d).
//
//   FID            Frechet distance between Gaussians fitted to two feature
//                  sets: |mu1 - mu2|^2 + tr(S1 + S2 - 2 (S1^1/2 S2 S1^1/2)^1/2)
//                  (unbiased covariances; square roots of the symmetric
//                  positive semi-definite matrices by eigen-decomposition,
//                  negative eigenvalues from rounding clamped to 0)
//   accuracy       recognizer's cell == the cell the motion was conditioned on
//                  (real motions: their true cell)
//   diversity      mean Euclidean feature distance over random pairs (200)
//   multimodality  the same within each cell (20 pairs per cell), averaged over
//                  the cells that have two motions or more
//
// Plausibility, on trajectories in metres (rate = frames-1 / duration):
//   rigid distances: the standard deviation over time of each distance that
//     is rigid on a real body - the 6 pairs of head markers, shoulder width
//     (LSHO-RSHO), the 6 pairs of waist markers - averaged per group;
//   bowl-hand: distance from BOWL to the nearer hand marker, averaged over
//     the frames where the bowl moves faster than 0.15 m/s (the motion
//     window's start speed);
//   foot sliding: horizontal speed of a toe marker while it is planted (its
//     height within 2 cm of that toe's lowest point in the motion, at both
//     ends of a frame step), averaged over planted steps of both feet;
//   impossible motion (the study's Figure 6.10, the bowl passing through the
//     body): in some frame the BOWL marker lies inside the torso box, the
//     box with its base at the hip centre (mean of the 4 waist markers) and
//     its top at the shoulder centre, half-width half the shoulder width
//     along the shoulder line, half-depth half the distance between the
//     front (ASI) and back (PSI) waist-marker pairs, front-back axis
//     orthogonal to the other two. The markers sit on the skin, so the box
//     lies inside the body: a bowl inside it is certainly penetrating.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "core/generate/wgan_trainer.h"
#include "core/models/classifier.h"

namespace motion {

// Frechet distance between the Gaussians of two feature sets (rows = samples;
// at least 2 rows each, same columns).
double frechet_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
// Frechet distance of two Gaussians given by their statistics.
double frechet_distance(const Eigen::VectorXd& mu1, const Eigen::MatrixXd& s1, const Eigen::VectorXd& mu2,
                        const Eigen::MatrixXd& s2);
// Mean distance over `pairs` random pairs of distinct rows (NaN with < 2 rows).
double feature_diversity(const Eigen::MatrixXd& features, int pairs, uint64_t seed);
// Mean over cells (with >= 2 rows) of the mean distance of `pairs` random same-cell pairs (NaN if none).
double feature_multimodality(const Eigen::MatrixXd& features, const std::vector<int64_t>& cells, int pairs,
                             uint64_t seed);

struct PlausibilityStats {
  int64_t motions = 0;
  double head_rigid_std_m = 0;
  double shoulder_rigid_std_m = 0;
  double waist_rigid_std_m = 0;
  double bowl_hand_distance_m = 0;  // NaN when the bowl never moves
  double foot_sliding_mps = 0;
  double impossible_rate = 0;
};
// First frame at which the bowl is inside the torso box, or -1.
int64_t bowl_inside_torso_frame(const Trial& motion);
// Over motions on the canonical markers (any order), each with its frame rate.
PlausibilityStats plausibility(const std::vector<Trial>& motions);

struct RecognizerOptions {
  int epochs = 30;
  int augment_copies = 10;
  uint64_t seed = 1;
};

// The feature extractor of the evaluation.
class MotionRecognizer {
 public:
  // Trains on real synthesis-sampled trials (their cells of `schema`).
  static MotionRecognizer train(const std::vector<const SynthesisTrial*>& trials, const ConditionSchema& schema,
                                const RecognizerOptions& options, const TrainingCallback& progress = {},
                                std::stop_token stop = {});
  const ConditionSchema& schema() const { return schema_; }
  double train_accuracy() const { return train_accuracy_; }
  // Features (N, 24) and predicted cells of 32 x 48 motions in metres.
  Eigen::MatrixXd features(const std::vector<FeatureMatrix>& motions) const;
  std::vector<int64_t> predict(const std::vector<FeatureMatrix>& motions) const;

 private:
  MotionRecognizer(ConditionSchema schema, uint64_t seed);
  ConditionSchema schema_;
  std::shared_ptr<Classifier<float>> net_;
  FeatureNormalization normalization_;
  double train_accuracy_ = 0;
};

struct MotionSetMetrics {
  int64_t n = 0;
  double fid_train = 0, fid_test = 0;
  double accuracy = 0;
  double diversity = 0, multimodality = 0;
  PlausibilityStats plausibility;
};

struct GeneratorEvaluationOptions {
  int64_t count = 1000;  // generated motions
  uint64_t seed = 1;     // generation, pairs
  // Latent truncation of the generated motions (generator_model.h); unset:
  // the model's default, the one it serves with.
  std::optional<double> truncation;
  int diversity_pairs = 200;
  int multimodality_pairs = 20;
  RecognizerOptions recognizer;
};

// generated: `count` motions conditioned on the labels of randomly drawn
// training trials (so the label mix is the training set's); fid_train / fid_test
// against the real training / held-out motions (fid_test NaN without held-out).
// real: the held-out real motions in place of the generated ones; its
// fid_train is FID(held-out, train) and its fid_test the FID between two
// halves of the held-out set (a noise floor; NaN under 4 motions).
// Unconditional models get NaN accuracy and multimodality for `generated`.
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
  DurationMetrics durations;
  double recognizer_train_accuracy = 0;
  std::vector<std::string> recognizer_classes;
  int64_t train_trials = 0, test_trials = 0;
};
GeneratorEvaluation evaluate_generator(const GeneratorModel& model, const SynthesisSplit& split,
                                       const GeneratorEvaluationOptions& options,
                                       const TrainingCallback& recognizer_progress = {});

}  // namespace motion
