#include "core/generate/generator_metrics.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/autograd/grad_mode.h"
#include "core/classify/classifier_model.h"
#include "core/eval/feature_metrics.h"
#include "core/eval/sample_moments.h"
#include "core/generate/generator_run.h"
#include "core/ops/ops.h"
#include "core/train/classifier_trainer.h"

namespace motion {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

int64_t bowl_inside_torso_frame(const Trial& t) { return first_frame_inside_torso(t, "BOWL"); }

PlausibilityStats plausibility(const std::vector<Trial>& motions) {
  PlausibilityStats s;
  static_cast<MotionPlausibility&>(s) = motion_plausibility(motions);
  if (motions.empty()) return s;
  int64_t impossible = 0;
  for (const Trial& t : motions) {
    if (bowl_inside_torso_frame(t) >= 0) ++impossible;
  }
  s.impossible_rate = static_cast<double>(impossible) / static_cast<double>(motions.size());
  return s;
}

// ---- evaluation

namespace {

std::vector<Trial> trajectories(const std::vector<const SynthesisTrial*>& trials) {
  std::vector<Trial> out;
  for (const SynthesisTrial* t : trials) {
    out.push_back(from_feature_matrix(t->features, static_cast<double>(t->features.rows() - 1) / t->duration_s, t->id));
  }
  return out;
}

// Of log-durations: the mean duration (of exp(v)) and the population
// standard deviation of v.
struct LogDurationStats {
  double mean_s, std_log;
};
LogDurationStats log_duration_stats(const std::vector<double>& v) {
  double sum = 0, sum_exp = 0, sum_sq = 0;
  for (double x : v) {
    sum += x;
    sum_exp += std::exp(x);
    sum_sq += x * x;
  }
  const auto n = static_cast<double>(v.size());
  const double mean = sum / n;
  return {sum_exp / n, std::sqrt(std::max(0.0, sum_sq / n - mean * mean))};
}

}  // namespace

std::vector<double> nearest_neighbour_distances(const Eigen::MatrixXf& queries, const Eigen::MatrixXf& references) {
  if (references.rows() == 0 || queries.cols() != references.cols()) {
    throw std::invalid_argument("nearest_neighbour_distances: need references of the queries' size");
  }
  const Eigen::VectorXf reference_norms = references.rowwise().squaredNorm();
  std::vector<double> out;
  constexpr Eigen::Index kBlock = 64;  // queries per product with the references
  for (Eigen::Index begin = 0; begin < queries.rows(); begin += kBlock) {
    const Eigen::Index count = std::min(kBlock, queries.rows() - begin);
    const Eigen::MatrixXf cross = references * queries.middleRows(begin, count).transpose();
    for (Eigen::Index i = 0; i < count; ++i) {
      const double q = queries.row(begin + i).squaredNorm();
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < references.rows(); ++j) {
        best = std::min(best, q + static_cast<double>(reference_norms[j]) - 2.0 * static_cast<double>(cross(j, i)));
      }
      out.push_back(std::sqrt(std::max(0.0, best) / static_cast<double>(queries.cols())));
    }
  }
  return out;
}

namespace {

// Rows: the motions normalised with the model's statistics, flattened.
Eigen::MatrixXf normalised_rows(const std::vector<FeatureMatrix>& motions, const FeatureNormalization& n) {
  if (motions.empty()) return {};
  Eigen::MatrixXf rows(static_cast<Eigen::Index>(motions.size()), motions.front().size());
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const FeatureMatrix f = n.applied(motions[i]);
    rows.row(static_cast<Eigen::Index>(i)) = Eigen::Map<const Eigen::RowVectorXf>(f.data(), f.size());
  }
  return rows;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

MemorisationStats memorisation_against(const Eigen::MatrixXf& references, const std::vector<FeatureMatrix>& generated,
                                       const std::vector<FeatureMatrix>& unseen, const FeatureNormalization& n) {
  MemorisationStats m;
  const std::vector<double> g = nearest_neighbour_distances(normalised_rows(generated, n), references);
  const std::vector<double> r =
      unseen.empty() ? std::vector<double>{} : nearest_neighbour_distances(normalised_rows(unseen, n), references);
  m.generated = static_cast<int64_t>(g.size());
  m.real = static_cast<int64_t>(r.size());
  m.generated_median = median_of(g);
  m.real_median = median_of(r);
  m.generated_mean = sample_mean(g);
  m.real_mean = sample_mean(r);
  if (r.empty()) {
    m.generated_below_real_p5 = kNaN;
  } else {
    std::vector<double> sorted = r;
    std::sort(sorted.begin(), sorted.end());
    const double p5 = sorted[static_cast<std::size_t>(0.05 * static_cast<double>(sorted.size() - 1))];
    m.generated_below_real_p5 =
        static_cast<double>(std::count_if(g.begin(), g.end(), [p5](double d) { return d < p5; })) /
        static_cast<double>(g.size());
  }
  return m;
}

MemorisationStats memorisation(const std::vector<FeatureMatrix>& generated, const std::vector<FeatureMatrix>& train,
                               const std::vector<FeatureMatrix>& unseen, const FeatureNormalization& n) {
  return memorisation_against(normalised_rows(train, n), generated, unseen, n);
}

// Against the augmented training set the model was trained on, when its
// provenance allows rebuilding it (generated = 0 otherwise).
MemorisationStats augmented_memorisation(const GeneratorModel& model, const SynthesisSplit& split,
                                         const std::vector<FeatureMatrix>& generated,
                                         const std::vector<FeatureMatrix>& unseen) {
  GanTrainingSet augmented;
  try {
    augmented = training_set_of(model, split.train);
  } catch (const std::invalid_argument&) {
    return {};
  }
  const int64_t rows = augmented.x.size(0), values = augmented.x.numel() / std::max<int64_t>(1, rows);
  const Eigen::MatrixXf references =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(augmented.x.data(), rows,
                                                                                              values);
  return memorisation_against(references, generated, unseen, model.normalization);
}

// Timed motions of trials (their weight label) and of generated motions.
std::vector<TimedMotion> timed(const std::vector<const SynthesisTrial*>& trials) {
  std::vector<TimedMotion> out;
  for (const SynthesisTrial* t : trials) out.push_back({t->features, t->duration_s, t->labels.weight});
  return out;
}

// The kinematic FID, the stepping and the weight effects of the generated motions (and the real ones).
void kinematic_figures(const GeneratorModel& model, const SynthesisSplit& split,
                       const std::vector<GeneratedMotion>& generated, const std::vector<int64_t>& reference_rows,
                       GeneratorEvaluation& e) {
  std::vector<TimedMotion> made;
  for (const GeneratedMotion& g : generated) {
    const auto w = g.labels.find("weight");
    made.push_back({to_feature_matrix(g.trial), g.duration_s, w == g.labels.end() ? std::string() : w->second});
  }
  const std::vector<TimedMotion> train = timed(split.train), held_out = timed(split.test);
  std::vector<TimedMotion> reference;
  for (int64_t r : reference_rows) reference.push_back(train[static_cast<std::size_t>(r)]);
  e.kinematic = kinematic_fid(made, train, held_out, reference);
  e.stepping_generated = stepping(made);
  e.stepping_real_train = stepping(train);
  e.stepping_held_out = stepping(held_out);
  for (const ConditionField& field : model.schema().fields()) {
    if (field.name != "weight") continue;
    e.weight_generated = weight_effects(made, field.values);
    e.weight_real_train = weight_effects(train, field.values);
  }
}

// The motions an evaluation compares, prepared once for every recognizer.
struct EvaluationSets {
  ConditionSchema schema;  // the recognizer's
  std::vector<FeatureMatrix> generated, train, test;
  std::vector<int64_t> generated_cells, train_cells, test_cells;
  std::vector<int64_t> reference_rows;  // size-matched reference: rows of train
};

RecognizerRun run_recognizer(const EvaluationSets& sets, const std::vector<const SynthesisTrial*>& train_trials,
                             bool conditional, const GeneratorEvaluationOptions& options, uint64_t seed,
                             const TrainingCallback& progress) {
  RecognizerOptions ro = options.recognizer;
  ro.seed = seed;
  const MotionRecognizer recognizer = MotionRecognizer::train(train_trials, sets.schema, ro, progress);
  RecognizerRun run;
  run.seed = seed;
  run.train_accuracy = recognizer.train_accuracy();
  run.validation_accuracy = recognizer.validation_accuracy();
  run.best_epoch = recognizer.best_epoch();
  const Eigen::MatrixXd train = recognizer.features(sets.train);
  const Eigen::MatrixXd gen = recognizer.features(sets.generated);
  const bool have_test = sets.test.size() >= 2;
  const Eigen::MatrixXd test = recognizer.features(sets.test);
  const uint64_t s = options.seed;
  run.generated_fid_train = frechet_distance(gen, train);
  run.generated_fid_test = have_test ? frechet_distance(gen, test) : kNaN;
  run.generated_diversity = feature_diversity(gen, options.diversity_pairs, derive_seed(s, 8));
  if (conditional) {
    const std::vector<int64_t> predicted = recognizer.predict(sets.generated);
    run.generated_accuracy = cell_accuracy(predicted, sets.generated_cells);
    run.generated_field_accuracy = field_accuracy(sets.schema, predicted, sets.generated_cells);
    run.generated_multimodality =
        feature_multimodality(gen, sets.generated_cells, options.multimodality_pairs, derive_seed(s, 9));
  } else {
    run.generated_accuracy = run.generated_multimodality = kNaN;
  }
  const std::vector<int64_t> predicted_train = recognizer.predict(sets.train);
  run.real_train_accuracy = cell_accuracy(predicted_train, sets.train_cells);
  run.real_train_field_accuracy = field_accuracy(sets.schema, predicted_train, sets.train_cells);
  run.real_train_diversity = feature_diversity(train, options.diversity_pairs, derive_seed(s, 8));
  run.real_train_multimodality =
      feature_multimodality(train, sets.train_cells, options.multimodality_pairs, derive_seed(s, 9));
  if (!have_test) {
    run.real_fid_train = run.real_fid_test = run.real_accuracy = run.real_diversity = run.real_multimodality = kNaN;
    run.fid_matched = run.fid_matched_floor = kNaN;
    return run;
  }
  run.real_fid_train = frechet_distance(test, train);
  const int64_t half = test.rows() / 2;
  run.real_fid_test = half >= 2 ? frechet_distance(test.topRows(half), test.bottomRows(test.rows() - half)) : kNaN;
  const std::vector<int64_t> predicted = recognizer.predict(sets.test);
  run.real_accuracy = cell_accuracy(predicted, sets.test_cells);
  run.real_field_accuracy = field_accuracy(sets.schema, predicted, sets.test_cells);
  run.real_diversity = feature_diversity(test, options.diversity_pairs, derive_seed(s, 8));
  run.real_multimodality = feature_multimodality(test, sets.test_cells, options.multimodality_pairs, derive_seed(s, 9));
  Eigen::MatrixXd reference(static_cast<Eigen::Index>(sets.reference_rows.size()), train.cols());
  for (std::size_t i = 0; i < sets.reference_rows.size(); ++i) {
    reference.row(static_cast<Eigen::Index>(i)) = train.row(sets.reference_rows[i]);
  }
  const Eigen::Index n = std::min<Eigen::Index>(test.rows(), gen.rows());
  run.fid_matched = frechet_distance(gen.topRows(n), reference.topRows(n));
  run.fid_matched_floor = frechet_distance(test.topRows(n), reference.topRows(n));
  return run;
}

// The feature-space means over the recognizer runs into the evaluation.
void average_runs(GeneratorEvaluation& e) {
  const auto k = static_cast<double>(e.recognizers.size());
  MotionSetMetrics& g = e.generated;
  MotionSetMetrics& r = e.real;
  g.fid_train = g.fid_test = g.accuracy = g.diversity = g.multimodality = 0;
  r.fid_train = r.fid_test = r.accuracy = r.diversity = r.multimodality = 0;
  e.real_train_diversity = e.real_train_multimodality = e.recognizer_train_accuracy = e.real_train_accuracy = 0;
  e.fid_matched = e.fid_matched_floor = 0;
  for (const RecognizerRun& run : e.recognizers) {
    g.fid_train += run.generated_fid_train / k;
    g.fid_test += run.generated_fid_test / k;
    g.accuracy += run.generated_accuracy / k;
    g.diversity += run.generated_diversity / k;
    g.multimodality += run.generated_multimodality / k;
    r.fid_train += run.real_fid_train / k;
    r.fid_test += run.real_fid_test / k;
    r.accuracy += run.real_accuracy / k;
    r.diversity += run.real_diversity / k;
    r.multimodality += run.real_multimodality / k;
    e.real_train_diversity += run.real_train_diversity / k;
    e.real_train_multimodality += run.real_train_multimodality / k;
    e.recognizer_train_accuracy += run.train_accuracy / k;
    e.fid_matched += run.fid_matched / k;
    e.fid_matched_floor += run.fid_matched_floor / k;
    for (const auto& [field, a] : run.generated_field_accuracy) g.field_accuracy[field] += a / k;
    for (const auto& [field, a] : run.real_field_accuracy) r.field_accuracy[field] += a / k;
    e.real_train_accuracy += run.real_train_accuracy / k;
    for (const auto& [field, a] : run.real_train_field_accuracy) e.real_train_field_accuracy[field] += a / k;
  }
}

DurationMetrics duration_metrics(const GeneratorModel& model, const std::vector<GeneratedMotion>& generated,
                                 const std::vector<const SynthesisTrial*>& test) {
  DurationMetrics d;
  d.motion_term = model.durations.motion_term().active();
  std::vector<double> generated_log;
  for (const auto& g : generated) generated_log.push_back(std::log(g.duration_s));
  const LogDurationStats generated_stats = log_duration_stats(generated_log);
  d.generated_mean_s = generated_stats.mean_s;
  d.generated_std_log = generated_stats.std_log;
  if (test.size() < 2) {
    d.rmse_log = d.rmse_log_cell_only = d.real_mean_s = d.real_std_log = kNaN;
    return d;
  }
  std::vector<double> real_log;
  double squared = 0, squared_cell_only = 0;
  for (const SynthesisTrial* t : test) {
    const double truth = std::log(t->duration_s);
    real_log.push_back(truth);
    const int64_t cell = model.schema().cell_index(model.schema().labels_of(t->labels));
    const FeatureMatrix normalised = model.normalization.applied(t->features);
    squared += std::pow(truth - model.durations.predicted_log(cell, normalised.data()), 2);
    squared_cell_only += std::pow(truth - model.durations.mean_log(cell), 2);
  }
  const auto n = static_cast<double>(test.size());
  d.rmse_log = std::sqrt(squared / n);
  d.rmse_log_cell_only = std::sqrt(squared_cell_only / n);
  const LogDurationStats real_stats = log_duration_stats(real_log);
  d.real_mean_s = real_stats.mean_s;
  d.real_std_log = real_stats.std_log;
  return d;
}

}  // namespace

GeneratorEvaluation evaluate_generator(const GeneratorModel& model, const SynthesisSplit& split,
                                       const GeneratorEvaluationOptions& options,
                                       const TrainingCallback& recognizer_progress) {
  if (split.train.size() < 2) throw std::invalid_argument("evaluate_generator: need at least 2 training trials");
  if (options.count < 2) throw std::invalid_argument("evaluate_generator: count must be at least 2");
  if (options.recognizer_seeds < 1) throw std::invalid_argument("evaluate_generator: recognizer_seeds must be >= 1");
  GeneratorEvaluation e;
  EvaluationSets sets{recognizer_schema(model, options.recognizer_fields), {}, {}, {}, {}, {}, {}, {}};
  for (int64_t c = 0; c < sets.schema.cell_count(); ++c) e.recognizer_classes.push_back(sets.schema.cell_name(c));
  e.train_trials = static_cast<int64_t>(split.train.size());
  e.test_trials = static_cast<int64_t>(split.test.size());
  sets.train = trial_features(split.train);
  sets.test = trial_features(split.test);
  sets.train_cells = cells_of(sets.schema, split.train);
  sets.test_cells = cells_of(sets.schema, split.test);

  // Generated motions, labels drawn from the training trials.
  Rng rng(derive_seed(options.seed, 7));
  std::vector<ConditionLabels> labels;
  std::vector<const SynthesisTrial*> requested_trials;
  for (int64_t i = 0; i < options.count; ++i) {
    const SynthesisTrial* t = split.train[static_cast<std::size_t>(uniform_index(rng, split.train.size()))];
    labels.push_back(synthesis_condition(model.schema(), t->labels, t->features));
    requested_trials.push_back(t);
    sets.generated_cells.push_back(sets.schema.cell_index(sets.schema.labels_of(t->labels)));
  }
  for (std::size_t i = 0; i < split.test.size(); ++i) {
    sets.reference_rows.push_back(static_cast<int64_t>(uniform_index(rng, split.train.size())));
  }
  const std::vector<GeneratedMotion> generated = model.generate_each(labels, options.seed, options.truncation);
  std::vector<Trial> gen_trials;
  for (const auto& g : generated) {
    sets.generated.push_back(to_feature_matrix(g.trial));
    gen_trials.push_back(g.trial);
  }
  e.generated.n = options.count;
  e.generated.plausibility = plausibility(gen_trials);
  e.generated.strict = strict_plausibility(gen_trials);
  e.real.n = static_cast<int64_t>(split.test.size());
  if (!split.test.empty()) {
    const std::vector<Trial> real_trials = trajectories(split.test);
    e.real.plausibility = plausibility(real_trials);
    e.real.strict = strict_plausibility(real_trials);
  }
  e.matched_n = std::min<int64_t>(options.count, e.real.n);
  e.memorisation = memorisation(sets.generated, sets.train, sets.test, model.normalization);
  e.memorisation_augmented = augmented_memorisation(model, split, sets.generated, sets.test);
  kinematic_figures(model, split, generated, sets.reference_rows, e);
  for (int s = 0; s < options.recognizer_seeds; ++s) {
    const uint64_t seed =
        s == 0 ? options.recognizer.seed : derive_seed(options.recognizer.seed, static_cast<uint64_t>(s));
    e.recognizers.push_back(
        run_recognizer(sets, split.train, !model.schema().empty(), options, seed, recognizer_progress));
  }
  average_runs(e);
  e.durations = duration_metrics(model, generated, split.test);
  if (model.schema().scene_inputs().size() == kSceneInputs) {
    std::vector<SceneValues> requested, measured;
    for (std::size_t i = 0; i < generated.size(); ++i) {
      SceneValues r{};
      for (std::size_t k = 0; k < kSceneInputs; ++k) r[k] = model.schema().scene_value(labels[i], k);
      requested.push_back(r);
      measured.push_back(measure_scene(sets.generated[i], bowl_marker_above_table_m(requested_trials[i]->labels.size)));
    }
    e.scene_train = scene_error_stats(requested, measured);
    if (!split.test.empty())
      e.scene_held_out = scene_errors(model, split.test, derive_seed(options.seed, 11), options.truncation);
    e.scene_grid = scene_grid_errors(model, derive_seed(options.seed, 12), kGridMotionsPerCell);
    if (model.bowl_end_warp && !split.test.empty()) {
      GeneratorModel network = model;
      network.bowl_end_warp = false;
      e.scene_held_out_network = scene_errors(network, split.test, derive_seed(options.seed, 11), options.truncation);
    }
  }
  return e;
}

}  // namespace motion
