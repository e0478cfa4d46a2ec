#include "core/generate/motion_recognizer.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "core/autograd/grad_mode.h"
#include "core/classify/classifier_model.h"
#include "core/ops/ops.h"
#include "core/train/classifier_trainer.h"

namespace motion {

namespace {

// The trials of up to `count` participants chosen with the seed (validation;
// at most all but one participant), and the rest.
void split_by_participants(const std::vector<const SynthesisTrial*>& trials, int count, uint64_t seed,
                           std::vector<const SynthesisTrial*>& fit, std::vector<const SynthesisTrial*>& validation) {
  const std::vector<std::string> people = shuffled_participants(trials, seed);
  const auto held_count = static_cast<std::size_t>(std::min<int64_t>(count, static_cast<int64_t>(people.size()) - 1));
  const std::set<std::string> held(people.begin(), people.begin() + static_cast<std::ptrdiff_t>(held_count));
  split_trials_by_participants(trials, held, fit, validation);
}

}  // namespace

MotionRecognizer::MotionRecognizer(ConditionSchema schema, uint64_t seed) : schema_(std::move(schema)) {
  Rng rng(seed);
  net_ = std::make_shared<Classifier<float>>(schema_.cell_count(), rng, 0.5f, /*bowl_branch=*/true);
}

MotionRecognizer MotionRecognizer::train(const std::vector<const SynthesisTrial*>& trials,
                                         const ConditionSchema& schema, const RecognizerOptions& options,
                                         const TrainingCallback& progress, std::stop_token stop) {
  MotionRecognizer r(schema, derive_seed(options.seed, 1));
  std::vector<const SynthesisTrial*> fit, validation;
  if (options.validation_participants > 0) {
    split_by_participants(trials, options.validation_participants, derive_seed(options.seed, 3), fit, validation);
  } else {
    fit = trials;
  }
  AugmentationOptions augmentation = AugmentationOptions::classification();
  augmentation.copies = std::max(1, options.augment_copies);
  const GanTrainingSet set = build_gan_training_set(fit, schema, augmentation, options.seed, r.normalization_);
  const LabelledSequences data{set.x, set.cells};
  LabelledSequences held;
  if (!validation.empty()) {
    AugmentationOptions none = AugmentationOptions::classification();
    none.copies = 1;
    const GanTrainingSet v = build_gan_training_set(validation, schema, none, options.seed, r.normalization_);
    held = LabelledSequences{v.x, v.cells};
  }
  Classifier<float>* net = r.net_.get();
  const TrainableClassifier trainable{net, [net](const TensorF& x, Rng& rng, bool training) {
                                        return training ? net->forward(x, rng) : net->forward(x);
                                      }};
  ClassifierTrainingOptions training;
  training.epochs = options.epochs;
  training.seed = derive_seed(options.seed, 2);
  training.patience = validation.empty() ? 0 : options.patience;
  training.learning_rate = options.learning_rate;
  training.choose_by = options.choose_by;
  const ClassifierTrainingResult result = train_classifier(trainable, data, held, training, progress, stop);
  net->set_training(false);
  r.train_accuracy_ = score_classifier(trainable, data).accuracy;
  r.validation_accuracy_ =
      validation.empty() ? std::numeric_limits<double>::quiet_NaN() : score_classifier(trainable, held).accuracy;
  r.best_epoch_ = validation.empty() ? result.epochs_run : result.best_epoch;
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

std::vector<std::string> shuffled_participants(const std::vector<const SynthesisTrial*>& trials, uint64_t seed) {
  std::vector<std::string> people;
  for (const SynthesisTrial* t : trials) people.push_back(t->labels.participant);
  std::sort(people.begin(), people.end());
  people.erase(std::unique(people.begin(), people.end()), people.end());
  Rng rng(seed);
  portable_shuffle(people, rng);
  return people;
}

void split_trials_by_participants(const std::vector<const SynthesisTrial*>& trials, const std::set<std::string>& held,
                                  std::vector<const SynthesisTrial*>& rest,
                                  std::vector<const SynthesisTrial*>& of_held) {
  for (const SynthesisTrial* t : trials) (held.count(t->labels.participant) ? of_held : rest).push_back(t);
}

ConditionSchema recognizer_schema(const GeneratorModel& model, const std::vector<std::string>& fields) {
  if (fields.empty()) return model.schema().empty() ? ConditionSchema::study() : model.schema();
  std::vector<ConditionField> chosen;
  for (const std::string& name : fields) {
    const auto& own = model.schema().fields();
    const auto f = std::find_if(own.begin(), own.end(), [&](const ConditionField& c) { return c.name == name; });
    if (f == own.end()) {
      throw std::invalid_argument("recognizer field '" + name + "' is not a condition field of the model (" +
                                  model.schema().describe() + ")");
    }
    chosen.push_back(*f);
  }
  return ConditionSchema(std::move(chosen));
}

std::vector<FeatureMatrix> trial_features(const std::vector<const SynthesisTrial*>& trials) {
  std::vector<FeatureMatrix> out;
  for (const SynthesisTrial* t : trials) out.push_back(t->features);
  return out;
}

std::vector<int64_t> cells_of(const ConditionSchema& schema, const std::vector<const SynthesisTrial*>& trials) {
  std::vector<int64_t> cells;
  for (const SynthesisTrial* t : trials) cells.push_back(schema.cell_index(schema.labels_of(t->labels)));
  return cells;
}

double cell_accuracy(const std::vector<int64_t>& predicted, const std::vector<int64_t>& truth) {
  if (truth.empty()) return std::numeric_limits<double>::quiet_NaN();
  int64_t correct = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) correct += predicted[i] == truth[i];
  return static_cast<double>(correct) / static_cast<double>(truth.size());
}

std::map<std::string, double> field_accuracy(const ConditionSchema& schema, const std::vector<int64_t>& predicted,
                                             const std::vector<int64_t>& truth) {
  std::map<std::string, double> out;
  if (truth.empty()) return out;
  for (const auto& [field, value] : schema.cell_labels(0)) {
    int64_t right = 0;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      right += schema.cell_labels(predicted[i]).at(field) == schema.cell_labels(truth[i]).at(field);
    }
    out[field] = static_cast<double>(right) / static_cast<double>(truth.size());
  }
  return out;
}

}  // namespace motion
