// Classification of raw trials as Classify does it, shared by Classify and
// ClassifyStream: the served classifiers of a request's tasks (one snapshot),
// the request's marker aliases over the server's, and one trial's results.
#pragma once

#include <google/protobuf/map.h>
#include <google/protobuf/repeated_field.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/classify/classifier_model.h"
#include "core/mocap/naming/marker_mapping.h"
#include "core/mocap/trial.h"
#include "motion/v1/motion.pb.h"
#include "server/model_registry.h"

namespace motion::server {

using ServedClassifiers = std::vector<std::shared_ptr<const ServedClassifier>>;

// The classifiers for `tasks` (empty: every task with a loaded classifier).
// An unknown task is INVALID_ARGUMENT naming `field`[i]; a known one without
// a model, or no model at all, FAILED_PRECONDITION.
// `point_set` picks each task's model for input of that set (model_registry.h).
ServedClassifiers served_classifiers(const ModelRegistry& models,
                                     const google::protobuf::RepeatedPtrField<std::string>& tasks,
                                     const VersionSelector& selector, const std::string& field = "tasks",
                                     PointSet point_set = PointSet::kMarkers);

// One request's classifiers per point set: each set's looked up once, at its
// first use, so every sequence of a set answers from the same snapshot.
class RequestClassifiers {
 public:
  RequestClassifiers(const ModelRegistry& models, const google::protobuf::RepeatedPtrField<std::string>& tasks,
                     VersionSelector selector)
      : models_(models), tasks_(tasks), selector_(std::move(selector)) {}
  // Throws as served_classifiers.
  const ServedClassifiers& of(PointSet set);
  // Every classifier a sequence was answered with, once per set looked up.
  std::vector<std::shared_ptr<const ServedClassifier>> used() const;

 private:
  const ModelRegistry& models_;
  const google::protobuf::RepeatedPtrField<std::string>& tasks_;
  VersionSelector selector_;
  std::map<PointSet, ServedClassifiers> by_set_;
};

// The window each served classifier reads from a raw trial (the model's stored
// preprocessing; models with the same preprocessing share it). Throws as
// classify_raw_trial.
std::vector<FeatureMatrix> raw_trial_windows(const Trial& trial, const ServedClassifiers& served,
                                             const MarkerAliases& aliases);

// One TaskResult per served classifier for a raw trial (the model's stored
// preprocessing; models with the same preprocessing share the features).
// Throws what prepare_for_classification throws (RejectedTrial, NoMotionError,
// InvalidTrial, std::invalid_argument). With the batch-invariant GEMM, as
// Classify's batches (the same window, the same bits).
void classify_raw_trial(const Trial& trial, const ServedClassifiers& served, const MarkerAliases& aliases,
                        google::protobuf::RepeatedPtrField<v1::TaskResult>* results);

// A classification's result as the wire's TaskResult.
void fill_task_result(const ServedClassifier& served, const Classification& result, v1::TaskResult* out);

}  // namespace motion::server
