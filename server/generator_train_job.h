// Train with target "generator": the request's GeneratorHyperparameters
// checked into a generator run (core/generate/generator_run.h), and the job
// that trains it on the loaded trials, streams its epochs, writes a training
// checkpoint per epoch into the model folder (<model>/.training/<job_id>.ckpt)
// and publishes.
#pragma once

#include <functional>
#include <stop_token>
#include <string>
#include <vector>

#include "core/generate/generator_run.h"
#include "core/mocap/trial.h"
#include "motion/v1/motion.pb.h"
#include "server/model_registry.h"

namespace motion::server {

struct GeneratorTrainPlan {
  GeneratorRunOptions run;
  std::string model_name;   // the model folder published into
  std::string resume_job;   // empty: fresh networks
  std::string resume_path;  // the resumed job's checkpoint (absolute)
};

// Throws RequestError: INVALID_ARGUMENT naming generator.<field> and its
// limit; NOT_FOUND for a resume_job without a checkpoint under `model_root`.
GeneratorTrainPlan plan_generator_training(const v1::GeneratorHyperparameters& h, const std::string& model_root);

// <model_root>/<model>/.training/<job_id>.ckpt
std::string generator_job_checkpoint(const std::string& model_root, const std::string& model, const std::string& job);

// What a training job reports to and works on.
struct TrainJobContext {
  std::string job_id;
  std::string model_root;
  ModelRegistry* models = nullptr;
  std::function<void(v1::TrainEvent)> emit;
  std::function<void(double)> progress_ratio;  // overall 0..1
  std::stop_token stop;
};

struct GeneratorJobSettings {
  GeneratorTrainPlan plan;
  std::string corpus_description;
  bool publish = false, force = false;
};

// Prepares `trials` for synthesis, trains, and (when asked) publishes as the
// next version of plan.model_name, then reloads it. Returns false when
// stopped (the epoch checkpoint is kept). Throws std::invalid_argument for
// data the run cannot use (no usable trial, labels outside the schema).
bool train_generator_job(const GeneratorJobSettings& settings, const std::vector<Trial>& trials,
                         const TrainJobContext& context);

}  // namespace motion::server
