#include "core/classify/classifier_model.h"
#include "core/io/comma_list.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/autograd/grad_mode.h"
#include "core/mocap/naming/markers.h"
#include "core/ops/loss.h"

namespace motion {
namespace {

const std::string& required(const Checkpoint& c, const std::string& key, const std::string& source) {
  const auto it = c.metadata.find(key);
  if (it == c.metadata.end()) throw CheckpointError("checkpoint '" + source + "': metadata '" + key + "' is missing");
  return it->second;
}

}  // namespace

std::string to_string(ClassifierArchitecture a) { return a == ClassifierArchitecture::kLstm ? "lstm" : "hierarchical"; }

ClassifierArchitecture parse_classifier_architecture(const std::string& name) {
  if (name == "hierarchical") return ClassifierArchitecture::kHierarchical;
  if (name == "lstm") return ClassifierArchitecture::kLstm;
  throw std::invalid_argument("unknown classifier architecture '" + name + "' (hierarchical, lstm)");
}

std::string to_string(Task task) {
  switch (task) {
    case Task::kWeight:
      return "weight";
    case Task::kBalance:
      return "balance";
    case Task::kStrategy:
      return "strategy";
  }
  return "?";
}

Task parse_task(const std::string& name) {
  if (name == "weight") return Task::kWeight;
  if (name == "balance") return Task::kBalance;
  if (name == "strategy") return Task::kStrategy;
  throw std::invalid_argument("unknown task '" + name + "' (weight, balance, strategy)");
}

ClassifierModel::ClassifierModel(Task task, ClassifierArchitecture architecture, uint64_t init_seed, float dropout)
    : task_(task), architecture_(architecture), classes_(task_classes(task)) {
  Rng rng(init_seed);
  const auto n = static_cast<int64_t>(classes_.size());
  if (architecture == ClassifierArchitecture::kHierarchical) {
    hierarchical_ = std::make_shared<Classifier<float>>(n, rng, dropout);
    module_ = hierarchical_.get();
  } else {
    lstm_ = std::make_shared<LstmClassifier<float>>(n, rng);
    module_ = lstm_.get();
  }
  module_->set_training(false);
}

TensorF ClassifierModel::forward(const TensorF& x, Rng& rng, bool training) const {
  if (hierarchical_) return training ? hierarchical_->forward(x, rng) : hierarchical_->forward(x);
  return lstm_->forward(x);
}

TrainableClassifier ClassifierModel::trainable() {
  return {module_, [this](const TensorF& x, Rng& rng, bool training) { return forward(x, rng, training); }};
}

std::vector<std::vector<double>> ClassifierModel::probabilities_normalized(const TensorF& x) const {
  NoGradGuard no_grad;
  Rng unused(0);
  const TensorF p = softmax(forward(x, unused, false));
  const int64_t k = p.shape()[1];
  std::vector<std::vector<double>> out(static_cast<std::size_t>(p.shape()[0]));
  for (int64_t i = 0; i < p.shape()[0]; ++i)
    out[static_cast<std::size_t>(i)].assign(p.data() + i * k, p.data() + (i + 1) * k);
  return out;
}

TensorF normalized_batch(const std::vector<FeatureMatrix>& features, const FeatureNormalization& normalization) {
  if (features.empty()) throw std::invalid_argument("normalized_batch: no sequences");
  const int64_t frames = features.front().rows();
  TensorF x = TensorF::empty({static_cast<int64_t>(features.size()), frames, kFeatureCount});
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (features[i].rows() != frames || features[i].cols() != kFeatureCount) {
      throw std::invalid_argument("normalized_batch: every sequence must be " + std::to_string(frames) + " x 48");
    }
    float* dst = x.data() + static_cast<int64_t>(i) * frames * kFeatureCount;
    std::copy_n(features[i].data(), frames * kFeatureCount, dst);
    if (normalization.features() > 0) normalization.apply(dst, frames);
  }
  return x;
}

Classification ClassifierModel::classify_features(const FeatureMatrix& features) const {
  return classification(window_probabilities({features}).front());
}

std::vector<std::vector<double>> ClassifierModel::window_probabilities(
    const std::vector<FeatureMatrix>& windows) const {
  return probabilities_normalized(normalized_batch(windows, normalization));
}

Classification ClassifierModel::classification(std::vector<double> p) const {
  if (!std::all_of(p.begin(), p.end(), [](double v) { return std::isfinite(v); })) {
    std::string values;
    for (const double v : p) values += (values.empty() ? "" : ", ") + std::to_string(v);
    throw NonFiniteOutputError("classifier " + to_string(task_) + ": the network's output is not finite (" + values +
                               ")");
  }
  Classification c;
  c.classes = classes_;
  c.label = classes_[static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin())];
  c.probabilities = std::move(p);
  return c;
}

Classification ClassifierModel::classify_trial(const Trial& raw, const MarkerAliases& aliases) const {
  return classify_features(prepare_for_classification(raw, preprocessing, aliases).features);
}

Checkpoint ClassifierModel::to_checkpoint() const {
  Checkpoint c;
  for (const auto& [name, t] : module_->state()) c.tensors.emplace_back(name, t.clone());
  c.metadata["model.kind"] = "classifier";
  c.metadata["classifier.architecture"] = to_string(architecture_);
  c.metadata["classifier.task"] = to_string(task_);
  c.metadata["classifier.classes"] = join_list(classes_);
  normalization.write_metadata(c.metadata);
  preprocessing.write_metadata(c.metadata);
  for (const auto& [key, value] : provenance) c.metadata["provenance." + key] = value;
  return c;
}

ClassifierModel ClassifierModel::from_checkpoint(const Checkpoint& c, const std::string& source) {
  if (required(c, "model.kind", source) != "classifier") {
    throw CheckpointError("checkpoint '" + source + "' holds a '" + c.metadata.at("model.kind") +
                          "' model, not a classifier");
  }
  try {
    const Task task = parse_task(required(c, "classifier.task", source));
    ClassifierModel model(task, parse_classifier_architecture(required(c, "classifier.architecture", source)), 0);
    if (split_commas(required(c, "classifier.classes", source)) != model.classes_) {
      throw CheckpointError("checkpoint '" + source + "': classes '" + c.metadata.at("classifier.classes") +
                            "' do not match task " + to_string(task));
    }
    model.normalization = FeatureNormalization::from_metadata(c.metadata);
    if (model.normalization.features() != kFeatureCount) {
      throw CheckpointError("checkpoint '" + source + "': normalisation has " +
                            std::to_string(model.normalization.features()) + " features, expected 48");
    }
    model.preprocessing = ClassificationPreprocessing::from_metadata(c.metadata);
    for (const auto& [key, value] : c.metadata) {
      if (key.rfind("provenance.", 0) == 0) model.provenance[key.substr(11)] = value;
    }
    assign_named_tensors(c, model.module_->state());
    return model;
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    throw CheckpointError("checkpoint '" + source + "': " + e.what());
  }
}

void ClassifierModel::save(const std::string& path) const { save_checkpoint(path, to_checkpoint()); }

ClassifierModel ClassifierModel::load(const std::string& path) { return from_checkpoint(load_checkpoint(path), path); }

}  // namespace motion
