// One generator training run, as `motion-lab train generator` and motiond's
// Train (target "generator") both run it: the corpus split by participants,
// the model (fresh, or the weights, statistics and Adam state of a resumed
// checkpoint), the augmented training set, the rigid output layer's fit, the
// duration model, the provenance the published model carries, then, after
// train_gan, the duration motion term's calibration and the run's figures.
// The caller loads and prepares the corpus, runs train_gan with its own
// progress reporting, and publishes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/generate/generator_model.h"
#include "core/generate/wgan_trainer.h"
#include "core/train/gan_resume_state.h"

namespace motion {

// Seed of the generated motions the duration motion term is centred on
// (finish_generator_run, and `motion-lab publish generator --refit-durations`).
inline constexpr uint64_t kDurationCalibrationSeed = 20261214;

// The augmentation's scale centre by name: "trunk" (the study's) or "floor"
// (GeneratorRunOptions::scale_about_floor); throws std::invalid_argument.
bool parse_scale_centre(const std::string& name);
const char* scale_centre_name(bool about_floor);

struct GeneratorRunOptions {
  GanVariant variant = GanVariant::kWganGp;
  std::vector<std::string> condition = {"weight", "balance"};  // empty: unconditional
  // The scene as continuous inputs beside the condition (scene_condition.h),
  // their ranges and defaults from the training trials (with_scene_inputs).
  bool scene_inputs = false;
  GeneratorOutput output = GeneratorOutput::kMarkers;
  // Copies per training trial (the original is one).
  int augment_factor = static_cast<int>(gan_default("augmentation_factor"));
  bool scale_about_floor = false;  // augmentation scales about the trunk centre's floor point (augmentation.h)
  // Augmentation scales by a factor uniform in 1 +/- this, [0, kMaxScaleSpread].
  double scale_spread = gan_default("scale_spread");
  int held_out_participants = static_cast<int>(gan_default("held_out_participants"));  // 0: every trial trains
  uint64_t seed = 1;                 // split (seed), augmentation (stream 1), networks (2), training (3)
  std::optional<double> truncation;  // the published default; unset: the resumed model's, else 0
  // epochs, batch_size, n_critic, gp_lambda, learning_rate, max_critic_steps and the
  // extra losses; seed and resume_from are set by set_up_generator_run.
  GanTrainingOptions training;
};

// The options' value of hyperparameter h (gan_hyperparameters.h).
double gan_hyperparameter_value(const GeneratorRunOptions& options, const GanHyperparameter& h);
// Sets it; std::invalid_argument ("must be in [min, max] (got v)") outside its range.
void set_gan_hyperparameter(GeneratorRunOptions& options, const GanHyperparameter& h, double value);
// std::invalid_argument "<name>: must be in ..." for the first hyperparameter outside its range.
void check_gan_hyperparameters(const GeneratorRunOptions& options);

// What a run resumes from: a training checkpoint (weights and both Adams) or
// a model checkpoint (weights; Adam restarts).
struct GeneratorResume {
  std::string path;
  GeneratorModel model;
  GanResumeState state;  // empty for a model checkpoint
  // Keeps only the weights and the two networks' Adam states: the auxiliary
  // classifier, the run's draws and its sample order start afresh.
  void drop_auxiliary_and_draws();
};
// Throws CheckpointError / std::runtime_error naming the path.
GeneratorResume load_generator_resume(const std::string& path);

struct GeneratorRunSetup {
  SynthesisSplit split;  // points into the corpus given to set_up_generator_run
  GeneratorModel model;
  GanTrainingSet data;
  GanTrainingOptions training;
};

// Throws std::invalid_argument for a condition field the corpus's labels do
// not have, a hyperparameter check_gan_hyperparameters refuses, or trials whose labels
// the schema rejects. `corpus_description`
// goes to provenance["corpus"].
GeneratorRunSetup set_up_generator_run(const SynthesisCorpus& corpus, const GeneratorRunOptions& options,
                                       const std::string& corpus_description, const GeneratorResume* resume = nullptr);

// The augmented training set the run that made `model` trained on, rebuilt
// from its training trials `train` and its provenance (augmentation,
// scale_centre, scale_spread, seed), normalised with the model's statistics.
// Throws std::invalid_argument when the provenance lacks them.
GanTrainingSet training_set_of(const GeneratorModel& model, const std::vector<const SynthesisTrial*>& train);

// After train_gan: calibrates the duration motion term on the trained
// generator and records the run (epochs_run, critic and generator steps,
// seconds, seconds_per_critic_step, trained_at; "stopped" when interrupted)
// in model.provenance.
void finish_generator_run(GeneratorModel& model, const GanTrainingResult& result, int epochs_requested,
                          bool interrupted);

// training.log's per-epoch CSV: the header line and one row per epoch (from train_gan's progress).
std::string generator_training_log_header();
std::string generator_training_log_row(const TrainingProgress& epoch);

}  // namespace motion
