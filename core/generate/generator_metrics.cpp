#include "core/generate/generator_metrics.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/autograd/grad_mode.h"
#include "core/classify/classifier_model.h"
#include "core/ops/ops.h"
#include "core/train/classifier_trainer.h"

namespace motion {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::MatrixXd sqrt_psd(const Eigen::MatrixXd& m) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (m + m.transpose()));
  const Eigen::VectorXd root = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * root.asDiagonal() * es.eigenvectors().transpose();
}

void statistics(const Eigen::MatrixXd& x, Eigen::VectorXd& mu, Eigen::MatrixXd& cov) {
  if (x.rows() < 2) throw std::invalid_argument("frechet_distance: need at least 2 samples per set");
  mu = x.colwise().mean().transpose();
  const Eigen::MatrixXd centred = x.rowwise() - mu.transpose();
  cov = centred.transpose() * centred / static_cast<double>(x.rows() - 1);
}

double distance(const Eigen::MatrixXd& f, int64_t i, int64_t j) { return (f.row(i) - f.row(j)).norm(); }

// Mean distance of `pairs` random pairs of distinct members of `rows`.
double mean_pair_distance(const Eigen::MatrixXd& f, const std::vector<int64_t>& rows, int pairs, Rng& rng) {
  if (rows.size() < 2 || pairs < 1) return kNaN;
  double sum = 0;
  for (int p = 0; p < pairs; ++p) {
    const auto i = static_cast<std::size_t>(uniform_index(rng, rows.size()));
    auto j = static_cast<std::size_t>(uniform_index(rng, rows.size() - 1));
    if (j >= i) ++j;
    sum += distance(f, rows[i], rows[j]);
  }
  return sum / pairs;
}

Eigen::Vector3d position(const Trial& t, int64_t f, int64_t m) { return {t.at(f, m, 0), t.at(f, m, 1), t.at(f, m, 2)}; }

int64_t marker(const Trial& t, const char* name) {
  const int64_t m = t.marker_index(name);
  if (m < 0) throw std::invalid_argument("motion '" + t.id + "' has no marker " + name);
  return m;
}

// Mean over the pairs of the std over time of the pair's distance.
double rigid_std(const Trial& t, const std::vector<const char*>& names) {
  std::vector<int64_t> ms;
  for (const char* n : names) ms.push_back(marker(t, n));
  double sum = 0;
  int pairs = 0;
  for (std::size_t a = 0; a < ms.size(); ++a) {
    for (std::size_t b = a + 1; b < ms.size(); ++b) {
      double s = 0, s2 = 0;
      for (int64_t f = 0; f < t.frames; ++f) {
        const double d = (position(t, f, ms[a]) - position(t, f, ms[b])).norm();
        s += d;
        s2 += d * d;
      }
      const auto n = static_cast<double>(t.frames);
      sum += std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
      ++pairs;
    }
  }
  return sum / pairs;
}

}  // namespace

double frechet_distance(const Eigen::VectorXd& mu1, const Eigen::MatrixXd& s1, const Eigen::VectorXd& mu2,
                        const Eigen::MatrixXd& s2) {
  if (mu1.size() != mu2.size() || s1.rows() != mu1.size() || s2.rows() != mu2.size()) {
    throw std::invalid_argument("frechet_distance: dimensions differ");
  }
  const Eigen::MatrixXd r1 = sqrt_psd(s1);
  const Eigen::MatrixXd cross = sqrt_psd(r1 * s2 * r1);
  return std::max(0.0, (mu1 - mu2).squaredNorm() + s1.trace() + s2.trace() - 2.0 * cross.trace());
}

double frechet_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.cols() != b.cols()) throw std::invalid_argument("frechet_distance: feature sizes differ");
  Eigen::VectorXd mu1, mu2;
  Eigen::MatrixXd s1, s2;
  statistics(a, mu1, s1);
  statistics(b, mu2, s2);
  return frechet_distance(mu1, s1, mu2, s2);
}

double feature_diversity(const Eigen::MatrixXd& features, int pairs, uint64_t seed) {
  std::vector<int64_t> rows(static_cast<std::size_t>(features.rows()));
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = static_cast<int64_t>(i);
  Rng rng(seed);
  return mean_pair_distance(features, rows, pairs, rng);
}

double feature_multimodality(const Eigen::MatrixXd& features, const std::vector<int64_t>& cells, int pairs,
                             uint64_t seed) {
  if (static_cast<int64_t>(cells.size()) != features.rows()) {
    throw std::invalid_argument("feature_multimodality: one cell per row");
  }
  std::map<int64_t, std::vector<int64_t>> by_cell;
  for (std::size_t i = 0; i < cells.size(); ++i) by_cell[cells[i]].push_back(static_cast<int64_t>(i));
  Rng rng(seed);
  double sum = 0;
  int used = 0;
  for (const auto& [cell, rows] : by_cell) {
    if (rows.size() < 2) continue;
    sum += mean_pair_distance(features, rows, pairs, rng);
    ++used;
  }
  return used > 0 ? sum / used : kNaN;
}

int64_t bowl_inside_torso_frame(const Trial& t) {
  const int64_t bowl = marker(t, "BOWL"), lsho = marker(t, "LSHO"), rsho = marker(t, "RSHO");
  const int64_t lasi = marker(t, "LASI"), rasi = marker(t, "RASI"), lpsi = marker(t, "LPSI"), rpsi = marker(t, "RPSI");
  for (int64_t f = 0; f < t.frames; ++f) {
    const Eigen::Vector3d front = 0.5 * (position(t, f, lasi) + position(t, f, rasi));
    const Eigen::Vector3d back = 0.5 * (position(t, f, lpsi) + position(t, f, rpsi));
    const Eigen::Vector3d hip = 0.5 * (front + back);
    const Eigen::Vector3d shoulder = 0.5 * (position(t, f, lsho) + position(t, f, rsho));
    const Eigen::Vector3d axis = shoulder - hip;
    const double length = axis.norm();
    if (!(length > 1e-6)) continue;
    const Eigen::Vector3d up = axis / length;
    Eigen::Vector3d lateral = position(t, f, rsho) - position(t, f, lsho);
    lateral -= lateral.dot(up) * up;
    const double width = lateral.norm();
    if (!(width > 1e-6)) continue;
    lateral /= width;
    const Eigen::Vector3d depth_axis = up.cross(lateral);
    const double half_depth = 0.5 * std::abs((front - back).dot(depth_axis));
    const Eigen::Vector3d r = position(t, f, bowl) - hip;
    const double along = r.dot(up);
    if (along >= 0 && along <= length && std::abs(r.dot(lateral)) <= 0.5 * width &&
        std::abs(r.dot(depth_axis)) <= half_depth) {
      return f;
    }
  }
  return -1;
}

PlausibilityStats plausibility(const std::vector<Trial>& motions) {
  PlausibilityStats s;
  s.motions = static_cast<int64_t>(motions.size());
  if (motions.empty()) return s;
  double bowl_hand = 0, sliding = 0;
  int64_t moving_frames = 0, planted_steps = 0, impossible = 0;
  for (const Trial& t : motions) {
    s.head_rigid_std_m += rigid_std(t, {"LFHD", "RFHD", "LBHD", "RBHD"});
    s.shoulder_rigid_std_m += rigid_std(t, {"LSHO", "RSHO"});
    s.waist_rigid_std_m += rigid_std(t, {"LASI", "RASI", "LPSI", "RPSI"});
    if (bowl_inside_torso_frame(t) >= 0) ++impossible;
    const int64_t bowl = marker(t, "BOWL"), lh = marker(t, "LHND"), rh = marker(t, "RHND");
    const double dt = 1.0 / t.frame_rate_hz;
    for (int64_t f = 0; f + 1 < t.frames; ++f) {
      const double speed = (position(t, f + 1, bowl) - position(t, f, bowl)).norm() / dt;
      if (speed <= 0.15) continue;
      const Eigen::Vector3d b = 0.5 * (position(t, f, bowl) + position(t, f + 1, bowl));
      const Eigen::Vector3d l = 0.5 * (position(t, f, lh) + position(t, f + 1, lh));
      const Eigen::Vector3d r = 0.5 * (position(t, f, rh) + position(t, f + 1, rh));
      bowl_hand += std::min((b - l).norm(), (b - r).norm());
      ++moving_frames;
    }
    for (const char* toe : {"LTOE", "RTOE"}) {
      const int64_t m = marker(t, toe);
      double lowest = std::numeric_limits<double>::infinity();
      for (int64_t f = 0; f < t.frames; ++f) lowest = std::min(lowest, t.at(f, m, 2));
      for (int64_t f = 0; f + 1 < t.frames; ++f) {
        if (t.at(f, m, 2) > lowest + 0.02 || t.at(f + 1, m, 2) > lowest + 0.02) continue;
        const double dx = t.at(f + 1, m, 0) - t.at(f, m, 0), dy = t.at(f + 1, m, 1) - t.at(f, m, 1);
        sliding += std::hypot(dx, dy) / dt;
        ++planted_steps;
      }
    }
  }
  const auto n = static_cast<double>(motions.size());
  s.head_rigid_std_m /= n;
  s.shoulder_rigid_std_m /= n;
  s.waist_rigid_std_m /= n;
  s.bowl_hand_distance_m = moving_frames > 0 ? bowl_hand / static_cast<double>(moving_frames) : kNaN;
  s.foot_sliding_mps = planted_steps > 0 ? sliding / static_cast<double>(planted_steps) : 0.0;
  s.impossible_rate = static_cast<double>(impossible) / n;
  return s;
}

// ---- recognizer

MotionRecognizer::MotionRecognizer(ConditionSchema schema, uint64_t seed) : schema_(std::move(schema)) {
  Rng rng(seed);
  net_ = std::make_shared<Classifier<float>>(schema_.cell_count(), rng);
}

MotionRecognizer MotionRecognizer::train(const std::vector<const SynthesisTrial*>& trials,
                                         const ConditionSchema& schema, const RecognizerOptions& options,
                                         const TrainingCallback& progress, std::stop_token stop) {
  MotionRecognizer r(schema, derive_seed(options.seed, 1));
  AugmentationOptions augmentation = AugmentationOptions::classification();
  augmentation.copies = std::max(1, options.augment_copies);
  const GanTrainingSet set = build_gan_training_set(trials, schema, augmentation, options.seed, r.normalization_);
  LabelledSequences data{set.x, set.cells};
  Classifier<float>* net = r.net_.get();
  const TrainableClassifier trainable{net, [net](const TensorF& x, Rng& rng, bool training) {
                                        return training ? net->forward(x, rng) : net->forward(x);
                                      }};
  ClassifierTrainingOptions training;
  training.epochs = options.epochs;
  training.seed = derive_seed(options.seed, 2);
  train_classifier(trainable, data, LabelledSequences{}, training, progress, stop);
  net->set_training(false);
  r.train_accuracy_ = score_classifier(trainable, data).accuracy;
  return r;
}

Eigen::MatrixXd MotionRecognizer::features(const std::vector<FeatureMatrix>& motions) const {
  if (motions.empty()) return Eigen::MatrixXd(0, 24);
  NoGradGuard no_grad;
  const TensorF x = normalized_batch(motions, normalization_);
  const int64_t n = x.shape()[0];
  Eigen::MatrixXd out;
  for (int64_t begin = 0; begin < n; begin += 256) {
    const int64_t b = std::min<int64_t>(256, n - begin);
    const TensorF h = relu(net_->fc->forward(net_->features(slice(x, 0, begin, b))));
    const int64_t k = h.shape()[1];
    if (out.size() == 0) out.resize(n, k);
    for (int64_t i = 0; i < b; ++i)
      for (int64_t j = 0; j < k; ++j) out(begin + i, j) = static_cast<double>(h.data()[i * k + j]);
  }
  return out;
}

std::vector<int64_t> MotionRecognizer::predict(const std::vector<FeatureMatrix>& motions) const {
  if (motions.empty()) return {};
  NoGradGuard no_grad;
  const TensorF x = normalized_batch(motions, normalization_);
  return predicted_classes(net_->forward(x));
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

std::vector<FeatureMatrix> features_of(const std::vector<const SynthesisTrial*>& trials) {
  std::vector<FeatureMatrix> out;
  for (const SynthesisTrial* t : trials) out.push_back(t->features);
  return out;
}

double accuracy_of(const std::vector<int64_t>& predicted, const std::vector<int64_t>& truth) {
  if (truth.empty()) return kNaN;
  int64_t correct = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) correct += predicted[i] == truth[i];
  return static_cast<double>(correct) / static_cast<double>(truth.size());
}

}  // namespace

namespace {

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

GeneratorEvaluation evaluate_generator(const GeneratorModel& model, const SynthesisSplit& split,
                                       const GeneratorEvaluationOptions& options,
                                       const TrainingCallback& recognizer_progress) {
  if (split.train.size() < 2) throw std::invalid_argument("evaluate_generator: need at least 2 training trials");
  if (options.count < 2) throw std::invalid_argument("evaluate_generator: count must be at least 2");
  GeneratorEvaluation e;
  const ConditionSchema rec_schema = model.schema().empty() ? ConditionSchema::study() : model.schema();
  const MotionRecognizer recognizer =
      MotionRecognizer::train(split.train, rec_schema, options.recognizer, recognizer_progress);
  e.recognizer_train_accuracy = recognizer.train_accuracy();
  for (int64_t c = 0; c < rec_schema.cell_count(); ++c) e.recognizer_classes.push_back(rec_schema.cell_name(c));
  e.train_trials = static_cast<int64_t>(split.train.size());
  e.test_trials = static_cast<int64_t>(split.test.size());

  const Eigen::MatrixXd train_features = recognizer.features(features_of(split.train));
  const bool have_test = split.test.size() >= 2;
  const Eigen::MatrixXd test_features = recognizer.features(features_of(split.test));

  // Generated motions, labels drawn from the training trials.
  Rng rng(derive_seed(options.seed, 7));
  std::vector<ConditionLabels> labels;
  std::vector<int64_t> true_cells;
  for (int64_t i = 0; i < options.count; ++i) {
    const SynthesisTrial* t = split.train[static_cast<std::size_t>(uniform_index(rng, split.train.size()))];
    labels.push_back(model.schema().labels_of(t->labels));
    true_cells.push_back(rec_schema.cell_index(rec_schema.labels_of(t->labels)));
  }
  const std::vector<GeneratedMotion> generated = model.generate_each(labels, options.seed, options.truncation);
  std::vector<FeatureMatrix> gen_matrices;
  std::vector<Trial> gen_trials;
  for (const auto& g : generated) {
    gen_matrices.push_back(to_feature_matrix(g.trial));
    gen_trials.push_back(g.trial);
  }
  const Eigen::MatrixXd gen_features = recognizer.features(gen_matrices);
  MotionSetMetrics& m = e.generated;
  m.n = options.count;
  m.fid_train = frechet_distance(gen_features, train_features);
  m.fid_test = have_test ? frechet_distance(gen_features, test_features) : kNaN;
  m.diversity = feature_diversity(gen_features, options.diversity_pairs, derive_seed(options.seed, 8));
  if (model.schema().empty()) {
    m.accuracy = kNaN;
    m.multimodality = kNaN;
  } else {
    m.accuracy = accuracy_of(recognizer.predict(gen_matrices), true_cells);
    m.multimodality =
        feature_multimodality(gen_features, true_cells, options.multimodality_pairs, derive_seed(options.seed, 9));
  }
  m.plausibility = plausibility(gen_trials);

  // Real held-out motions, measured the same way.
  MotionSetMetrics& r = e.real;
  r.n = static_cast<int64_t>(split.test.size());
  if (have_test) {
    std::vector<int64_t> cells;
    for (const SynthesisTrial* t : split.test) cells.push_back(rec_schema.cell_index(rec_schema.labels_of(t->labels)));
    r.fid_train = frechet_distance(test_features, train_features);
    const int64_t half = test_features.rows() / 2;
    r.fid_test =
        half >= 2 ? frechet_distance(test_features.topRows(half), test_features.bottomRows(test_features.rows() - half))
                  : kNaN;
    r.accuracy = accuracy_of(recognizer.predict(features_of(split.test)), cells);
    r.diversity = feature_diversity(test_features, options.diversity_pairs, derive_seed(options.seed, 8));
    r.multimodality =
        feature_multimodality(test_features, cells, options.multimodality_pairs, derive_seed(options.seed, 9));
    r.plausibility = plausibility(trajectories(split.test));
  } else {
    r.fid_train = r.fid_test = r.accuracy = r.diversity = r.multimodality = kNaN;
  }

  {
    std::vector<int64_t> cells;
    for (const SynthesisTrial* t : split.train) {
      cells.push_back(rec_schema.cell_index(rec_schema.labels_of(t->labels)));
    }
    e.real_train_diversity = feature_diversity(train_features, options.diversity_pairs, derive_seed(options.seed, 8));
    e.real_train_multimodality =
        feature_multimodality(train_features, cells, options.multimodality_pairs, derive_seed(options.seed, 9));
  }

  DurationMetrics& d = e.durations;
  d.motion_term = model.durations.motion_term().active();
  std::vector<double> generated_log;
  for (const auto& g : generated) generated_log.push_back(std::log(g.duration_s));
  const LogDurationStats generated_stats = log_duration_stats(generated_log);
  d.generated_mean_s = generated_stats.mean_s;
  d.generated_std_log = generated_stats.std_log;
  if (have_test) {
    std::vector<double> real_log;
    double squared = 0, squared_cell_only = 0;
    for (const SynthesisTrial* t : split.test) {
      const double truth = std::log(t->duration_s);
      real_log.push_back(truth);
      const int64_t cell = model.schema().cell_index(model.schema().labels_of(t->labels));
      const FeatureMatrix normalised = model.normalization.applied(t->features);
      squared += std::pow(truth - model.durations.predicted_log(cell, normalised.data()), 2);
      squared_cell_only += std::pow(truth - model.durations.mean_log(cell), 2);
    }
    const auto n = static_cast<double>(split.test.size());
    d.rmse_log = std::sqrt(squared / n);
    d.rmse_log_cell_only = std::sqrt(squared_cell_only / n);
    const LogDurationStats real_stats = log_duration_stats(real_log);
    d.real_mean_s = real_stats.mean_s;
    d.real_std_log = real_stats.std_log;
  } else {
    d.rmse_log = d.rmse_log_cell_only = d.real_mean_s = d.real_std_log = kNaN;
  }
  return e;
}

}  // namespace motion
