// Training the motion generator (study chapter 6, spec/architectures.md
// "WGAN-GP training"), conditional or not, on a training set that
// synthesis_corpus.h prepares.
//
// Loop: an epoch is one pass of the critic over the shuffled training set in
// batches of batch_size (a last partial batch is dropped; a set smaller than
// one batch is one batch). After every n_critic critic batches (counted
// across epochs) the generator takes one step.
//   WGAN-GP (kWganGp, kWganGpBn): critic loss mean(D(fake)) - mean(D(real))
//     + lambda GP (core/models/critic.h), generator loss -mean(D(G(z, y))).
//   Matching-aware critic (mismatch_weight w > 0; Reed et al. 2016,
//     "Generative Adversarial Text to Image Synthesis", GAN-CLS): real motions
//     paired with a wrong condition count as fakes, so the critic must read
//     the condition. WGAN-GP critic loss (1 - w) mean(D(fake, y))
//     + w mean(D(real, y')) - mean(D(real, y)) + lambda GP, y' the condition of
//     a random training sample of another schema cell; DCGAN likewise with
//     BCE(D(real, y'), 0) weighted w. The GP term is unchanged. w = 0 (the
//     default, the study's loss) skips the extra critic pass. The linear
//     WGAN form is unbounded: the gradient penalty constrains the critic's
//     slope in x, not in y, so the critic can widen the gap without limit
//     (measured: it diverged after ~55 epochs, docs/results-history.md). With
//     mismatch_margin m > 0 the term is a hinge instead, added to the WGAN-GP
//     loss: + w mean(relu(m - (D(real, y) - D(real, y')))), which stops
//     pushing once right labels score m above wrong ones.
//   Auxiliary classifier (aux_classifier_weight a > 0; after Odena et al.
//     2017, "Conditional Image Synthesis with Auxiliary Classifier GANs"): a
//     second network of the critic's shape without the condition input and
//     with one logit per schema cell learns, on the real batch of every critic
//     step, to tell the cell of a real motion (cross-entropy, its own Adam with
//     the same settings). The generator's loss gains a * CE(A(G(z, y)), cell(y)):
//     motions must be recognisable as the cell they were asked for, not only
//     realistic with the condition beside them. The classifier is trained on
//     real motions only, so it cannot be pulled toward what the generator
//     makes. It exists only during training: it is not part of the model or
//     of the training checkpoint, so a resumed run trains it afresh. a = 0
//     (the default, the study's loss) skips it.
//   Foot contact (foot_contact_weight f > 0): the generator's loss gains
//     f * foot_contact_loss(G(z, y)) (foot_contact_loss.h): planted toes
//     should not slide. f = 0 (the default, the study's loss) skips it.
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
//   DCGAN (kDcgan): discriminator loss BCE(D(real), real_label) +
//     BCE(D(fake), 0) on the logits (bce_with_logits, i.e. a sigmoid output),
//     generator loss BCE(D(G(z, y)), 1) (the non-saturating form); GP = 0.
// The generator's condition vectors are those of randomly drawn training
// samples, so the label mix is the data's. Randomness (shuffling, z, eps,
// those draws) comes from mt19937_64(seed) through the portable draws.
// Adam for both networks (1e-4, 0.5, 0.9). Resuming restores the weights of
// both networks (train_gan trains whatever `model` holds) and, from a
// training checkpoint, both optimizers' moments and step counts
// (gan_optimizer_state.h; options.initial_optimizer).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <stop_token>
#include <string>
#include <string_view>
#include <vector>

#include "core/generate/gan_hyperparameters.h"
#include "core/generate/gan_optimizer_state.h"
#include "core/generate/generator_model.h"
#include "core/generate/synthesis_corpus.h"
#include "core/mocap/dataset/augmentation.h"
#include "core/mocap/preprocessing/sampling.h"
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
  double mismatch_weight = gan_default("mismatch_weight");  // matching-aware critic (see above); needs a condition
  double mismatch_margin = gan_default("mismatch_margin");  // WGAN-GP: > 0 makes the mismatch term a hinge
  double aux_classifier_weight = gan_default("aux_classifier_weight");  // auxiliary cell classifier; needs a condition
  double foot_contact_weight = gan_default("foot_contact_weight");      // + w * foot_contact_loss (foot_contact_loss.h)
  double scene_weight = gan_default("scene_weight");          // + w * scene_end_loss (scene_loss.h); needs scene inputs
  double clearance_weight = gan_default("clearance_weight");  // + w * torso_clearance_loss (torso_clearance_loss.h)
  double roughness_weight = gan_default("roughness_weight");  // + w * roughness_excess_loss (roughness_loss.h)
  // Adam state to continue from (a run resumed from its training checkpoint);
  // empty: both optimizers start fresh.
  GanOptimizerState initial_optimizer;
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
  if (name == "scene_weight") return f(t.scene_weight), true;
  if (name == "clearance_weight") return f(t.clearance_weight), true;
  if (name == "roughness_weight") return f(t.roughness_weight), true;
  return false;
}

struct GanTrainingResult {
  int epochs_run = 0;  // completed epochs
  int64_t critic_steps = 0, generator_steps = 0;
  bool stopped = false;  // a stop was requested (or max_critic_steps reached)
  double seconds = 0;
  std::vector<TrainingProgress> history;
};

// Trains model.generator() and model.critic() in place on `data` (normalised
// with model.normalization). After every epoch: `progress` with metrics
// critic_loss, wasserstein (mean D(real) - mean D(fake); for DCGAN the logit
// gap), gradient_penalty, generator_loss, mismatch_gap (mean D(real, y) -
// mean D(real, y'); 0 when mismatch_weight is 0), aux_loss_real (the auxiliary
// classifier's cross-entropy on real batches) and aux_accuracy_fake (how often it
// names the requested cell of the generator's batches; both 0 when
// aux_classifier_weight is 0), foot_contact_loss (cm^2 per planted step of the
// generator's batches, 0 when foot_contact_weight is 0), scene_end_loss (m^2, 0
// when scene_weight is 0), torso_clearance_loss (cm^2 per motion, 0 when
// clearance_weight is 0), roughness_excess (0 when roughness_weight is 0) (epoch means; generator_loss and
// aux_accuracy_fake are NaN in an epoch without a generator step), critic_steps, seconds_per_critic_step; then
// `on_epoch` with the optimizers' state (e.g. an atomic checkpoint that can resume). `stop` is checked before every
// critic step. Both networks are left in eval mode.
GanTrainingResult train_gan(
    GeneratorModel& model, const GanTrainingSet& data, const GanTrainingOptions& options,
    const TrainingCallback& progress = {}, std::stop_token stop = {},
    const std::function<void(const TrainingProgress&, const GanOptimizerState&)>& on_epoch = {});

}  // namespace motion
