// Training the motion generator (study chapter 6, spec/architectures.md
// "WGAN-GP training"), conditional or not, on a training set that
// synthesis_corpus.h prepares: the conditional GAN loop of
// core/train/gan_trainer.h (its WGAN-GP or DCGAN loss from the model's
// variant, the matching-aware critic, the auxiliary classifier; the study's
// loss when their weights are 0, the defaults) on the model's generator and
// critic, with the motion terms of the generator's loss:
//   Foot contact (foot_contact_weight f > 0): the generator's loss gains
//     f * foot_contact_loss(G(z, y)) (foot_contact_loss.h): planted toes
//     should not slide; with foot_contact_step_cm > 0 a step moving that far or
//     further is a swing, not a plant; with foot_contact_lift_cm > 0 the
//     plants are weighed by the toe's height and lifting a moving toe lowers
//     the loss. f = 0 (the default, the study's loss)
//     skips it.
//   Swing lift (swing_lift_weight w > 0): the generator's loss gains
//     w * swing_lift_loss(G(z, y)) (swing_lift_loss.h): a moving toe lifts.
//   Scene (scene_weight s > 0, a generator with scene inputs): the generator's
//     loss gains s * scene_end_loss(G(z, y), y) (scene_loss.h): the bowl
//     should end where the condition asks. s = 0 (the default) skips it.
//   Torso clearance (clearance_weight k > 0): the generator's loss gains
//     k * torso_clearance_loss(G(z, y)) (torso_clearance_loss.h): hands and
//     bowl stay out of the torso. k = 0 (the default) skips it.
//   Roughness (roughness_weight r > 0): the generator's loss gains
//     r * roughness_excess_loss(G(z, y), real) (roughness_loss.h), real the
//     training set's marker roughness: no more jitter than real motions.
//     r = 0 (the default) skips it.
//   Speed (speed_weight v > 0): the generator's loss gains
//     v * speed_excess_loss(G(z, y), real) (speed_loss.h), real the training
//     set's marker step: markers travel no further per frame than in real
//     motions. v = 0 (the default) skips it.
//   Peak speed (peak_speed_weight p > 0): the generator's loss gains
//     p * peak_speed_shortfall_loss(G(z, y), real) (peak_speed_loss.h), real
//     the training set's marker peak step: each marker's fastest step in a
//     motion is as fast as in real motions. p = 0 (the default) skips it.
//   Scene height (scene_height_weight h > 0, scene inputs and the size in
//     the condition): the generator's loss gains h * scene_height_loss
//     (scene_loss.h): the bowl starts and ends on the tables' heights.
// On the motion corpus the matching-aware critic's linear form diverges after
// ~55 epochs (measured, docs/results-history.md); mismatch_margin makes it a
// hinge. Adam for both networks (1e-4, 0.5, 0.9). Resuming restores the
// weights of both networks (train_gan trains whatever `model` holds) and,
// from a training checkpoint, the rest of the run's state
// (core/train/gan_resume_state.h; options.resume_from).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <stop_token>
#include <string>
#include <string_view>
#include <vector>

#include "core/generate/gan_hyperparameters.h"
#include "core/generate/generator_model.h"
#include "core/generate/synthesis_corpus.h"
#include "core/mocap/dataset/augmentation.h"
#include "core/mocap/preprocessing/sampling.h"
#include "core/train/gan_trainer.h"
#include "core/train/training_progress.h"

namespace motion {

// The defaults and ranges of the numeric options are gan_hyperparameters.h's.
struct GanTrainingOptions {
  int epochs = static_cast<int>(gan_default("epochs"));
  int64_t batch_size = static_cast<int64_t>(gan_default("batch_size"));
  int n_critic = static_cast<int>(gan_default("n_critic"));
  double gp_lambda = gan_default("gp_lambda");
  double learning_rate = gan_default("learning_rate");
  double beta1 = 0.5, beta2 = 0.9;
  double real_label = 0.9;  // DCGAN: label smoothing of the real targets
  uint64_t seed = 1;        // shuffling, z, eps, generator labels
  // Stop after this many critic steps in total (0: no limit; smoke runs).
  int64_t max_critic_steps = static_cast<int64_t>(gan_default("max_critic_steps"));
  double mismatch_weight = gan_default("mismatch_weight");  // matching-aware critic (gan_trainer.h); needs a condition
  double mismatch_margin = gan_default("mismatch_margin");  // WGAN-GP: > 0 makes the mismatch term a hinge
  double aux_classifier_weight = gan_default("aux_classifier_weight");  // auxiliary cell classifier; needs a condition
  double foot_contact_weight = gan_default("foot_contact_weight");      // + w * foot_contact_loss (foot_contact_loss.h)
  double foot_contact_step_cm = gan_default("foot_contact_step_cm");    // foot_contact_loss's max_step_cm
  double foot_contact_lift_cm = gan_default("foot_contact_lift_cm");    // foot_contact_loss's lift_cm
  double swing_lift_weight = gan_default("swing_lift_weight");          // + w * swing_lift_loss (swing_lift_loss.h)
  double scene_weight = gan_default("scene_weight");          // + w * scene_end_loss (scene_loss.h); needs scene inputs
  double clearance_weight = gan_default("clearance_weight");  // + w * torso_clearance_loss (torso_clearance_loss.h)
  double roughness_weight = gan_default("roughness_weight");  // + w * roughness_excess_loss (roughness_loss.h)
  double scene_height_weight = gan_default("scene_height_weight");  // + w * scene_height_loss (scene_loss.h)
  double speed_weight = gan_default("speed_weight");                // + w * speed_excess_loss (speed_loss.h)
  double peak_speed_weight = gan_default("peak_speed_weight");  // + w * peak_speed_shortfall_loss (peak_speed_loss.h)
  // Adam state to continue from (a run resumed from its training checkpoint);
  // empty: both optimizers start fresh.
  GanResumeState resume_from;
};

// Calls f with the member of `training` (a GanTrainingOptions, const or not) that holds the
// hyperparameter `name` (gan_hyperparameters.h); false when it is not a training option.
template <typename Training, typename F>
bool with_training_member(Training& training, std::string_view name, F&& f) {
  auto& t = training;
  if (name == "epochs") return f(t.epochs), true;
  if (name == "batch_size") return f(t.batch_size), true;
  if (name == "n_critic") return f(t.n_critic), true;
  if (name == "learning_rate") return f(t.learning_rate), true;
  if (name == "gp_lambda") return f(t.gp_lambda), true;
  if (name == "max_critic_steps") return f(t.max_critic_steps), true;
  if (name == "mismatch_weight") return f(t.mismatch_weight), true;
  if (name == "mismatch_margin") return f(t.mismatch_margin), true;
  if (name == "aux_classifier_weight") return f(t.aux_classifier_weight), true;
  if (name == "foot_contact_weight") return f(t.foot_contact_weight), true;
  if (name == "foot_contact_step_cm") return f(t.foot_contact_step_cm), true;
  if (name == "foot_contact_lift_cm") return f(t.foot_contact_lift_cm), true;
  if (name == "swing_lift_weight") return f(t.swing_lift_weight), true;
  if (name == "scene_weight") return f(t.scene_weight), true;
  if (name == "clearance_weight") return f(t.clearance_weight), true;
  if (name == "roughness_weight") return f(t.roughness_weight), true;
  if (name == "scene_height_weight") return f(t.scene_height_weight), true;
  if (name == "speed_weight") return f(t.speed_weight), true;
  if (name == "peak_speed_weight") return f(t.peak_speed_weight), true;
  return false;
}

// Trains model.generator() and model.critic() in place on `data` (normalised
// with model.normalization), as core/train/gan_trainer.h's train_gan does,
// after checking every option against gan_hyperparameters.h's ranges.
// `progress` gets gan_trainer.h's metrics and the motion terms' epoch means:
// foot_contact_loss (cm^2 per planted step of the generator's batches),
// scene_end_loss (m^2), torso_clearance_loss (cm^2 per motion) and
// roughness_excess, scene_height_loss (m^2), speed_excess and peak_speed_shortfall, each 0 when its weight is 0 (NaN in
// an epoch without a generator step); `on_epoch` the optimizers' state. Both networks are left in eval mode.
GanTrainingResult train_gan(GeneratorModel& model, const GanTrainingSet& data, const GanTrainingOptions& options,
                            const TrainingCallback& progress = {}, std::stop_token stop = {},
                            const GanEpochCallback& on_epoch = {});

}  // namespace motion
