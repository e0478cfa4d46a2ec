#include "server/trial_classification.h"

#include <algorithm>

#include "core/mocap/naming/markers.h"
#include "core/mocap/naming/subject_prefix.h"
#include "core/ops/gemm_invariant.h"
#include "server/client_text.h"
#include "server/request_error.h"

namespace motion::server {
namespace {

std::map<std::string, std::string> preprocessing_key(const ClassificationPreprocessing& p) {
  std::map<std::string, std::string> m;
  p.write_metadata(m);
  return m;
}

}  // namespace

ServedClassifiers served_classifiers(const ModelRegistry& models,
                                     const google::protobuf::RepeatedPtrField<std::string>& tasks,
                                     const VersionSelector& selector, const std::string& field, PointSet point_set) {
  ServedClassifiers served;
  if (tasks.empty()) {
    for (Task task : {Task::kWeight, Task::kBalance, Task::kStrategy})
      if (auto c = models.classifier(task, selector, point_set)) served.push_back(std::move(c));
    if (served.empty()) throw RequestError(grpc::StatusCode::FAILED_PRECONDITION, "no classifier model is loaded");
    return served;
  }
  constexpr int kTasks = 3;
  if (tasks.size() > kTasks) {
    throw invalid_argument(field + ": " + std::to_string(tasks.size()) + " entries, more than the " +
                           std::to_string(kTasks) + " tasks that exist (weight, balance, strategy; each at most once)");
  }
  std::vector<Task> seen;
  for (int i = 0; i < tasks.size(); ++i) {
    Task task;
    try {
      task = parse_task(tasks.Get(i));
    } catch (const std::invalid_argument&) {
      throw invalid_argument(field + "[" + std::to_string(i) + "]: unknown task '" + client_text(tasks.Get(i)) +
                             "' (weight, balance, strategy)");
    }
    if (std::find(seen.begin(), seen.end(), task) != seen.end()) {
      throw invalid_argument(field + "[" + std::to_string(i) + "]: task '" + tasks.Get(i) +
                             "' is listed twice (each task at most once)");
    }
    seen.push_back(task);
    auto c = models.classifier(task, selector, point_set);
    if (!c) {
      throw RequestError(grpc::StatusCode::FAILED_PRECONDITION,
                         "no classifier model is loaded for task " + tasks.Get(i));
    }
    served.push_back(std::move(c));
  }
  return served;
}

const ServedClassifiers& RequestClassifiers::of(PointSet set) {
  auto it = by_set_.find(set);
  if (it == by_set_.end())
    it = by_set_.emplace(set, served_classifiers(models_, tasks_, selector_, "tasks", set)).first;
  return it->second;
}

std::vector<std::shared_ptr<const ServedClassifier>> RequestClassifiers::used() const {
  std::vector<std::shared_ptr<const ServedClassifier>> out;
  for (const auto& [set, served] : by_set_) out.insert(out.end(), served.begin(), served.end());
  return out;
}

void fill_task_result(const ServedClassifier& served, const Classification& result, v1::TaskResult* r) {
  r->set_task(to_string(served.model->task()));
  r->set_label(result.label);
  for (const auto& name : result.classes) r->add_classes(name);
  for (double p : result.probabilities) r->add_probabilities(p);
  r->set_model_name(served.name);
  r->set_model_version(served.version);
}

std::vector<FeatureMatrix> raw_trial_windows(const Trial& trial, const ServedClassifiers& served,
                                             const MarkerAliases& aliases) {
  std::vector<FeatureMatrix> windows;
  std::map<std::string, std::string> last_key;
  for (const auto& c : served) {
    auto key = preprocessing_key(c->model->preprocessing);
    if (windows.empty() || key != last_key) {
      windows.push_back(prepare_for_classification(trial, c->model->preprocessing, aliases).features);
      last_key = std::move(key);
    } else {
      windows.push_back(windows.back());
    }
  }
  return windows;
}

void classify_raw_trial(const Trial& trial, const ServedClassifiers& served, const MarkerAliases& aliases,
                        google::protobuf::RepeatedPtrField<v1::TaskResult>* results) {
  const std::vector<FeatureMatrix> windows = raw_trial_windows(trial, served, aliases);
  const BatchInvariantGemm invariant;
  for (std::size_t i = 0; i < served.size(); ++i) {
    fill_task_result(*served[i], served[i]->model->classify_features(windows[i]), results->Add());
  }
}

}  // namespace motion::server
