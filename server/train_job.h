// A Train request turned into a classifier or generator run: validation of
// the request (target, data source, hyperparameters), the data phase
// (simulated corpus or a dataset under the data root, preprocessing) and the
// training itself (the generator's in generator_train_job.h), all
// interruptible through a stop token. Events go to `emit`; the caller
// (the streaming handler) forwards them to the client.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>

#include "core/classify/classifier_run.h"
#include "core/sim/corpus.h"
#include "motion/v1/motion.pb.h"
#include "server/generator_train_job.h"
#include "server/model_registry.h"

namespace motion::server {

struct TrainPlan {
  Task task = Task::kWeight;
  std::string model_name;  // classifier-<task>, or the generator's model folder
  ClassifierRunOptions run;
  std::optional<GeneratorTrainPlan> generator;  // target "generator"
  int epochs = 0;                               // planned, either kind
  bool simulated = true;
  sim::SimulatorConfig corpus;
  std::string dataset_dir;  // absolute, under the data root
  std::string data_root;    // every manifest entry must resolve under it (symlinks included)
  bool publish = false;
  bool force = false;  // publish as serving even when the promotion gate refuses
  std::string describe;
};

// Throws RequestError (INVALID_ARGUMENT, PERMISSION_DENIED, FAILED_PRECONDITION,
// NOT_FOUND for a generator's resume_job without a checkpoint under `model_root`).
TrainPlan plan_training(const v1::TrainRequest& request, const std::string& data_root,
                        const std::string& model_root = "");

enum class TrainOutcome { kFinished, kCancelled, kFailed };

struct TrainJobResult {
  TrainOutcome outcome = TrainOutcome::kFailed;
  std::string reason;         // for kFailed
  bool precondition = false;  // kFailed by the data (FAILED_PRECONDITION) rather than internally
};

// Runs the plan; when asked and not stopped, publishes into `model_root`
// through the promotion gate (core/classify/promotion_gate.h; a generator
// into a folder with versions is a candidate unless force) and reloads the
// model in `models`. `progress_ratio` receives the overall progress 0..1.
TrainJobResult run_training(const TrainPlan& plan, const std::string& job_id, const std::string& model_root,
                            ModelRegistry& models, const std::function<void(v1::TrainEvent)>& emit,
                            const std::function<void(double)>& progress_ratio, std::stop_token stop);

}  // namespace motion::server
