#include "core/train/classifier_trainer.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/autograd/engine.h"
#include "core/autograd/grad_mode.h"
#include "core/ops/loss.h"
#include "core/optim/optimizer.h"
#include "core/tensor/storage.h"

namespace motion {
namespace {

// Whether a validation score beats the best so far: by accuracy (ties broken
// by the lower loss) or by loss alone.
bool improves(const ClassifierScore& val, const ClassifierTrainingResult& best, EpochChoice choose_by) {
  if (choose_by == EpochChoice::kLoss) return val.loss < best.best_val_loss;
  return val.accuracy > best.best_val_accuracy ||
         (val.accuracy == best.best_val_accuracy && val.loss < best.best_val_loss);
}

void check_data(const LabelledSequences& data, const char* what) {
  if (data.size() == 0) return;
  if (!data.x.defined() || data.x.shape().size() != 3 || data.x.shape()[0] != data.size()) {
    throw std::invalid_argument(std::string(what) + ": x must be (N, T, F) with N = number of labels");
  }
}

// Deterministic Fisher-Yates with the raw generator output (std::shuffle's
// algorithm is implementation-defined).
void shuffle_indices(std::vector<int64_t>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(rng() % i);
    std::swap(v[i - 1], v[j]);
  }
}

std::vector<TensorF> snapshot(const Module<float>& module) {
  std::vector<TensorF> copy;
  for (const auto& [name, t] : module.state()) copy.push_back(t.clone());
  return copy;
}

void restore(const Module<float>& module, const std::vector<TensorF>& copy) {
  const auto state = module.state();
  for (std::size_t i = 0; i < state.size(); ++i) {
    TensorF destination = state[i].second;
    std::copy_n(copy[i].data(), copy[i].numel(), destination.data());
  }
}

}  // namespace

LabelledSequences select_rows(const LabelledSequences& data, const std::vector<int64_t>& rows) {
  LabelledSequences out;
  const Shape& s = data.x.shape();
  const int64_t row_size = s[1] * s[2];
  out.x = TensorF::empty({static_cast<int64_t>(rows.size()), s[1], s[2]});
  out.labels.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i] < 0 || rows[i] >= data.size()) throw std::out_of_range("select_rows: row out of range");
    std::copy_n(data.x.data() + rows[i] * row_size, row_size, out.x.data() + static_cast<int64_t>(i) * row_size);
    out.labels.push_back(data.labels[static_cast<std::size_t>(rows[i])]);
  }
  return out;
}

ClassifierScore score_classifier(const TrainableClassifier& model, const LabelledSequences& data, int64_t batch_size) {
  ClassifierScore score;
  if (data.size() == 0) return score;
  NoGradGuard no_grad;
  Rng unused(0);
  double loss_sum = 0;
  int64_t correct = 0;
  for (int64_t begin = 0; begin < data.size(); begin += batch_size) {
    const int64_t end = std::min(data.size(), begin + batch_size);
    std::vector<int64_t> rows(static_cast<std::size_t>(end - begin));
    std::iota(rows.begin(), rows.end(), begin);
    const LabelledSequences batch = select_rows(data, rows);
    const TensorF logits = model.forward(batch.x, unused, false);
    loss_sum += static_cast<double>(cross_entropy(logits, batch.labels).item()) * static_cast<double>(end - begin);
    const std::vector<int64_t> predicted = predicted_classes(logits);
    for (std::size_t i = 0; i < predicted.size(); ++i) {
      score.predictions.push_back(predicted[i]);
      if (predicted[i] == batch.labels[i]) ++correct;
    }
  }
  score.loss = loss_sum / static_cast<double>(data.size());
  score.accuracy = static_cast<double>(correct) / static_cast<double>(data.size());
  return score;
}

ClassifierTrainingResult train_classifier(TrainableClassifier model, const LabelledSequences& train,
                                          const LabelledSequences& validation, const ClassifierTrainingOptions& options,
                                          const TrainingCallback& progress, std::stop_token stop,
                                          const std::function<void(const TrainingProgress&)>& on_improved) {
  if (model.module == nullptr || !model.forward) throw std::invalid_argument("train_classifier: no model");
  if (train.size() == 0) throw std::invalid_argument("train_classifier: the training set is empty");
  if (options.epochs < 1) throw std::invalid_argument("train_classifier: epochs must be >= 1");
  if (options.batch_size < 1) throw std::invalid_argument("train_classifier: batch_size must be >= 1");
  check_data(train, "training set");
  check_data(validation, "validation set");

  Rng rng(options.seed);
  keep_freed_memory_in_the_heap();
  model.module->set_training(true);
  Adam<float> adam(model.module->parameters(),
                   {.lr = options.learning_rate, .beta1 = options.beta1, .beta2 = options.beta2, .eps = 1e-8});
  ClassifierTrainingResult result;
  std::vector<TensorF> best_weights = snapshot(*model.module);
  bool have_best = false;
  int since_best = 0;
  std::vector<int64_t> order(static_cast<std::size_t>(train.size()));
  std::iota(order.begin(), order.end(), 0);
  const auto start = std::chrono::steady_clock::now();
  int64_t steps = 0;

  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    shuffle_indices(order, rng);
    double loss_sum = 0;
    int64_t correct = 0, seen = 0;
    for (int64_t begin = 0; begin < train.size(); begin += options.batch_size) {
      if (stop.stop_requested()) {
        result.stopped = true;
        break;
      }
      const int64_t end = std::min(train.size(), begin + options.batch_size);
      const std::vector<int64_t> rows(order.begin() + begin, order.begin() + end);
      const LabelledSequences batch = select_rows(train, rows);
      adam.zero_grad();
      const TensorF logits = model.forward(batch.x, rng, true);
      const TensorF loss = cross_entropy(logits, batch.labels);
      backward(loss);
      adam.step();
      ++steps;
      const std::vector<int64_t> predicted = predicted_classes(logits);
      for (std::size_t i = 0; i < predicted.size(); ++i) {
        if (predicted[i] == batch.labels[i]) ++correct;
      }
      loss_sum += static_cast<double>(loss.item()) * static_cast<double>(end - begin);
      seen += end - begin;
    }
    if (result.stopped && seen == 0) break;

    model.module->set_training(false);
    const ClassifierScore val = score_classifier(model, validation);
    model.module->set_training(true);
    TrainingProgress report;
    report.epoch = epoch;
    report.epochs = options.epochs;
    report.step = steps;
    report.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.eta_s = estimate_remaining_s(report.elapsed_s, epoch, options.epochs);
    report.metrics["train_loss"] = loss_sum / static_cast<double>(std::max<int64_t>(1, seen));
    report.metrics["train_accuracy"] = static_cast<double>(correct) / static_cast<double>(std::max<int64_t>(1, seen));
    if (validation.size() > 0) {
      report.metrics["val_loss"] = val.loss;
      report.metrics["val_accuracy"] = val.accuracy;
    }
    const bool better = validation.size() == 0 || !have_best || improves(val, result, options.choose_by);
    if (better) {
      have_best = true;
      result.best_epoch = epoch;
      result.best_val_accuracy = val.accuracy;
      result.best_val_loss = val.loss;
      best_weights = snapshot(*model.module);
      since_best = 0;
    } else {
      ++since_best;
    }
    report.improved = better;
    result.epochs_run = epoch;
    result.history.push_back(report);
    if (better && on_improved) {
      restore(*model.module, best_weights);  // already equal; keeps the contract explicit
      on_improved(report);
    }
    if (progress) progress(report);
    if (result.stopped) break;
    if (options.patience > 0 && since_best >= options.patience) break;
  }
  restore(*model.module, best_weights);
  model.module->set_training(false);
  return result;
}

}  // namespace motion
