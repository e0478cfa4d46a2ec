// Classification of raw trials as Classify does it, shared by Classify and
// ClassifyStream: the served classifiers of a request's tasks (one snapshot),
// the request's marker aliases over the server's, and one trial's results.
#pragma once

#include <google/protobuf/map.h>
#include <google/protobuf/repeated_field.h>

#include <memory>
#include <string>
#include <vector>

#include "core/classify/classifier_model.h"
#include "core/mocap/marker_mapping.h"
#include "core/mocap/trial.h"
#include "motion/v1/motion.pb.h"
#include "server/model_registry.h"

namespace motion::server {

using ServedClassifiers = std::vector<std::shared_ptr<const ServedClassifier>>;

// The classifiers for `tasks` (empty: every task with a loaded classifier).
// An unknown task is INVALID_ARGUMENT naming `field`[i]; a known one without
// a model, or no model at all, FAILED_PRECONDITION.
ServedClassifiers served_classifiers(const ModelRegistry& models,
                                     const google::protobuf::RepeatedPtrField<std::string>& tasks,
                                     const VersionSelector& selector, const std::string& field = "tasks");

// The server's alias table overlaid with a request's (which wins); at most 64
// entries, every target canonical (INVALID_ARGUMENT naming `field`).
MarkerAliases overlay_marker_aliases(const MarkerAliases& server,
                                     const google::protobuf::Map<std::string, std::string>& request,
                                     const std::string& field = "marker_aliases");

// One TaskResult per served classifier for a raw trial (the model's stored
// preprocessing; models with the same preprocessing share the features).
// Throws what prepare_for_classification throws (RejectedTrial, NoMotionError,
// InvalidTrial, std::invalid_argument).
void classify_raw_trial(const Trial& trial, const ServedClassifiers& served, const MarkerAliases& aliases,
                        google::protobuf::RepeatedPtrField<v1::TaskResult>* results);

// A classification's result as the wire's TaskResult.
void fill_task_result(const ServedClassifier& served, const Classification& result, v1::TaskResult* out);

}  // namespace motion::server
