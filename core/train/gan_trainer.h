// The training loop of a conditional GAN: a generator G(z, y) and a critic
// D(x, y) (core/models), trained on samples x with their condition vectors y
// and each sample's condition cell. The motion generator's trainer
// (core/generate/wgan_trainer.h) runs it with its own loss terms.
//
// Loop: an epoch is one pass of the critic over the shuffled training set in
// batches of batch_size (a last partial batch is dropped; a set smaller than
// one batch is one batch). After every n_critic critic batches (counted
// across epochs) the generator takes one step.
//   WGAN-GP (GanLoss::kWassersteinGp): critic loss mean(D(fake)) - mean(D(real))
//     + lambda GP (core/models/critic.h), generator loss -mean(D(G(z, y))).
//   Matching-aware critic (mismatch_weight w > 0; Reed et al. 2016,
//     "Generative Adversarial Text to Image Synthesis", GAN-CLS): real samples
//     paired with a wrong condition count as fakes, so the critic must read
//     the condition. WGAN-GP critic loss (1 - w) mean(D(fake, y))
//     + w mean(D(real, y')) - mean(D(real, y)) + lambda GP, y' the condition of
//     a random training sample of another cell; DCGAN likewise with
//     BCE(D(real, y'), 0) weighted w. The GP term is unchanged. w = 0 skips
//     the extra critic pass. The linear WGAN form is unbounded: the gradient
//     penalty constrains the critic's slope in x, not in y, so the critic can
//     widen the gap without limit. With mismatch_margin m > 0 the term is a
//     hinge instead, added to the WGAN-GP loss:
//     + w mean(relu(m - (D(real, y) - D(real, y')))), which stops pushing
//     once right conditions score m above wrong ones.
//   Auxiliary classifier (aux_classifier_weight a > 0; after Odena et al.
//     2017, "Conditional Image Synthesis with Auxiliary Classifier GANs"): a
//     second network of the critic's shape without the condition input and
//     with one logit per cell learns, on the real batch of every critic step,
//     to tell the cell of a real sample (cross-entropy, its own Adam with the
//     same settings). The generator's loss gains a * CE(A(G(z, y)), cell(y)):
//     samples must be recognisable as the cell they were asked for, not only
//     realistic with the condition beside them. The classifier is trained on
//     real samples only, so it cannot be pulled toward what the generator
//     makes. It exists only during training: it is not part of the networks
//     but of the run's resume state (its weights and Adam state). a = 0
//     skips it.
//   Generator loss terms (the caller's GeneratorLossTerm list): the
//     generator's loss gains weight * loss(G(z, y), y) for each term, in the
//     list's order, after the auxiliary term. A term of weight 0 is skipped.
//   DCGAN (GanLoss::kDcgan): discriminator loss BCE(D(real), real_label) +
//     BCE(D(fake), 0) on the logits (bce_with_logits, i.e. a sigmoid output),
//     generator loss BCE(D(G(z, y)), 1) (the non-saturating form); GP = 0.
// The generator's condition vectors are those of randomly drawn training
// samples, so the condition mix is the data's. Randomness (shuffling, z, eps,
// those draws) comes from mt19937_64(seed) through the portable draws
// (core/random/random.h). Adam for both networks. Resuming restores, besides
// the weights the networks hold, the run's state (gan_resume_state.h;
// options.resume_from): both optimizers, the auxiliary classifier, the
// random stream and the count of critic steps since the last generator
// step, so a run of N + M epochs equals one of N resumed for M.
#pragma once

#include <cstdint>
#include <functional>
#include <stop_token>
#include <string>
#include <vector>

#include "core/models/critic.h"
#include "core/models/generator.h"
#include "core/tensor/tensor.h"
#include "core/train/gan_resume_state.h"
#include "core/train/gan_training_set.h"
#include "core/train/training_progress.h"

namespace motion {

enum class GanLoss { kWassersteinGp, kDcgan };

// A term the generator's loss gains: weight * loss(generated, y), y the
// condition rows the batch was generated for (undefined when unconditional).
struct GeneratorLossTerm {
  std::string metric;  // the name of its epoch mean in the progress metrics
  double weight = 0;   // 0: not computed, its epoch mean is 0
  std::function<TensorF(const TensorF& generated, const TensorF& y)> loss;  // a scalar, with its graph
};

// The loop's settings. The defaults: the WGAN-GP paper's (Gulrajani et al.
// 2017: n_critic 5, lambda 10, Adam 1e-4, 0.5, 0.9), one epoch, every extra
// term off. The motion generator's trainer passes gan_hyperparameters.h's.
struct GanTrainerOptions {
  GanLoss loss = GanLoss::kWassersteinGp;
  int epochs = 1;
  int64_t batch_size = 64;
  int n_critic = 5;
  double gp_lambda = 10;  // WGAN-GP
  double learning_rate = 1e-4;
  double beta1 = 0.5, beta2 = 0.9;
  double real_label = 0.9;  // DCGAN: label smoothing of the real targets
  uint64_t seed = 1;        // shuffling, z, eps, generator conditions
  // Stop after this many critic steps in total (0: no limit).
  int64_t max_critic_steps = 0;
  double mismatch_weight = 0;        // matching-aware critic (see above); needs a condition
  double mismatch_margin = 0;        // WGAN-GP: > 0 makes the mismatch term a hinge
  double aux_classifier_weight = 0;  // auxiliary cell classifier; needs a condition
  int64_t cells = 0;                 // condition cells (the auxiliary classifier's logits); data.cells in [0, cells)
  // The run's state to continue from; empty: everything starts fresh.
  GanResumeState resume_from;
};

struct GanTrainingResult {
  int epochs_run = 0;  // completed epochs
  int64_t critic_steps = 0, generator_steps = 0;
  bool stopped = false;  // a stop was requested (or max_critic_steps reached)
  double seconds = 0;
  std::vector<TrainingProgress> history;
};

// After every epoch, with the run's resume state (e.g. for a checkpoint to resume from).
using GanEpochCallback = std::function<void(const TrainingProgress&, const GanResumeState&)>;

// Throws std::invalid_argument ("train_gan: ...") unless `data` fits the
// networks and `options` are usable: a non-empty set of (N, frames,
// features) samples with condition vectors as wide as both networks' input
// (none for 0), options within their ranges, a condition and two cells or
// more for the mismatch term, the WGAN-GP loss for its margin, a condition
// and every sample's cell below options.cells for the auxiliary classifier.
void check_gan_training(const Generator<float>& generator, const Critic<float>& critic, const GanTrainingSet& data,
                        const GanTrainerOptions& options, const std::vector<GeneratorLossTerm>& terms = {});

// Trains `generator` and `critic` in place on `data` (checked first, as
// check_gan_training does). After every epoch: `progress` with metrics
// critic_loss, wasserstein (mean D(real) - mean D(fake); for DCGAN the logit
// gap), gradient_penalty, generator_loss, mismatch_gap (mean D(real, y) -
// mean D(real, y'); 0 when mismatch_weight is 0), aux_loss_real (the
// auxiliary classifier's cross-entropy on real batches), aux_accuracy_fake
// (how often it names the requested cell of the generator's batches; both 0
// when aux_classifier_weight is 0), each term's metric (its unweighted mean
// over the generator's batches), critic_steps and seconds_per_critic_step
// (epoch means; generator_loss, aux_accuracy_fake and the terms are NaN in an
// epoch without a generator step); then `on_epoch` with the run's resume
// state, both networks in eval mode meanwhile. `stop` is checked before every
// critic step. Both networks are left in eval mode.
GanTrainingResult train_gan(Generator<float>& generator, Critic<float>& critic, const GanTrainingSet& data,
                            const GanTrainerOptions& options, const std::vector<GeneratorLossTerm>& terms = {},
                            const TrainingCallback& progress = {}, std::stop_token stop = {},
                            const GanEpochCallback& on_epoch = {});

}  // namespace motion
