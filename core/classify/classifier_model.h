// A trained classifier as the product ships it: the network (the study's
// hierarchical CNN or the LSTM baseline), its task and class names, the
// z-score statistics of its training split, the preprocessing it was trained
// with and where it came from. Saved as one checkpoint (core/io/checkpoint.h)
// whose metadata holds everything but the weights:
//   model.kind = classifier, classifier.architecture = hierarchical | lstm,
//   classifier.task = weight | balance | strategy, classifier.classes = a,b,...
//   normalization.*, preprocessing.*, provenance.* (corpus seed, split,
//   epochs, measured accuracy, command, ...).
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/classify/classification_preprocessing.h"
#include "core/io/checkpoint.h"
#include "core/mocap/dataset/splits.h"
#include "core/mocap/preprocessing/normalization.h"
#include "core/models/classifier.h"
#include "core/train/classifier_trainer.h"

namespace motion {

enum class ClassifierArchitecture { kHierarchical, kLstm };
std::string to_string(ClassifierArchitecture architecture);
ClassifierArchitecture parse_classifier_architecture(const std::string& name);  // throws std::invalid_argument
std::string to_string(Task task);
Task parse_task(const std::string& name);  // weight | balance | strategy; throws std::invalid_argument

// The network gave a probability that is not finite: never a label. An
// engine fault (or an input the caller should have bounded), not a class.
class NonFiniteOutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Classification {
  std::string label;                  // the most probable class
  std::vector<std::string> classes;   // class names, model order
  std::vector<double> probabilities;  // softmax, same order
};

class ClassifierModel {
 public:
  // A fresh, untrained model (PyTorch-default initialisation from `init_seed`).
  ClassifierModel(Task task, ClassifierArchitecture architecture, uint64_t init_seed, float dropout = 0.5f);

  Task task() const { return task_; }
  ClassifierArchitecture architecture() const { return architecture_; }
  const std::vector<std::string>& classes() const { return classes_; }
  int64_t parameter_count() const { return module_->parameter_count(); }

  FeatureNormalization normalization;
  ClassificationPreprocessing preprocessing;
  std::map<std::string, std::string> provenance;  // written as provenance.<key>

  // For train_classifier: inputs already normalised.
  TrainableClassifier trainable();

  // Class probabilities for normalised (B, 32, 48) inputs, eval mode. Thread-safe.
  std::vector<std::vector<double>> probabilities_normalized(const TensorF& x) const;
  // One already-sampled window in metres (32 x 48).
  Classification classify_features(const FeatureMatrix& features) const;
  // The class probabilities of several such windows in one forward pass (a
  // server batching many callers' sequences), in order.
  std::vector<std::vector<double>> window_probabilities(const std::vector<FeatureMatrix>& windows) const;
  // A window's probabilities as its Classification; throws NonFiniteOutputError when one is not finite.
  Classification classification(std::vector<double> probabilities) const;
  // A raw trial of any length, rate and marker naming: preprocess as stored, classify.
  Classification classify_trial(const Trial& raw, const MarkerAliases& aliases = {}) const;

  Checkpoint to_checkpoint() const;
  // Throws CheckpointError (naming `source`) for a checkpoint that is not a
  // classifier, has unknown settings, or whose tensors do not fit.
  static ClassifierModel from_checkpoint(const Checkpoint& checkpoint, const std::string& source);
  void save(const std::string& path) const;  // atomic
  static ClassifierModel load(const std::string& path);

 private:
  TensorF forward(const TensorF& x, Rng& rng, bool training) const;

  Task task_;
  ClassifierArchitecture architecture_;
  std::vector<std::string> classes_;
  std::shared_ptr<Classifier<float>> hierarchical_;
  std::shared_ptr<LstmClassifier<float>> lstm_;
  Module<float>* module_ = nullptr;
};

// Normalised model inputs (N, 32, 48) from feature matrices in metres.
TensorF normalized_batch(const std::vector<FeatureMatrix>& features, const FeatureNormalization& normalization);

}  // namespace motion
