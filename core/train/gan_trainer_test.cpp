// The conditional GAN loop on the models' generator and critic, with a small
// synthetic set (three condition cells, each shifting the samples): step
// counts, reports, stopping, determinism, the optimizer state through a
// checkpoint and a resumed run, the caller's generator loss terms, and the
// refusals of unusable options.
#include "core/train/gan_trainer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stop_token>

#include "core/io/checkpoint.h"
#include "core/ops/ops.h"
#include "core/optim/optimizer.h"
#include "core/parallel/thread_pool.h"
#include "tests/support/error_of.h"

namespace motion {
namespace {

using ::testing::HasSubstr;
using testing_support::error_of;

constexpr int64_t kCells = 3;

// n samples (n, 32, 48), sample i of cell i % kCells with its one-hot condition
// (none when unconditional), noise plus an offset by cell.
GanTrainingSet synthetic_set(int64_t n, bool conditional = true) {
  GanTrainingSet set;
  set.x = TensorF::empty({n, 32, 48});
  if (conditional) set.y = TensorF::zeros({n, kCells});
  std::mt19937_64 rng(7);
  std::normal_distribution<float> noise(0.f, 1.f);
  for (int64_t i = 0; i < n; ++i) {
    const int64_t cell = i % kCells;
    set.cells.push_back(cell);
    if (conditional) set.y.data()[i * kCells + cell] = 1;
    for (int64_t j = 0; j < 32 * 48; ++j) set.x.data()[i * 32 * 48 + j] = noise(rng) + 0.5f * static_cast<float>(cell);
  }
  return set;
}

// A generator and a critic for `loss` (the DCGAN discriminator with batch norm).
struct Networks {
  Rng init;
  Generator<float> g;
  Critic<float> d;
  Networks(GanLoss loss, int64_t cond_dim = kCells, uint64_t seed = 5)
      : init(seed), g(generator_config(cond_dim), init), d(critic_config(loss, cond_dim), init) {}

  static GeneratorConfig generator_config(int64_t cond_dim) {
    GeneratorConfig c;
    c.cond_dim = cond_dim;
    return c;
  }
  static CriticConfig critic_config(GanLoss loss, int64_t cond_dim) {
    CriticConfig c;
    c.cond_dim = cond_dim;
    c.batch_norm = loss == GanLoss::kDcgan;
    return c;
  }
};

GanTrainerOptions tiny_options(GanLoss loss = GanLoss::kWassersteinGp) {
  GanTrainerOptions o;
  o.loss = loss;
  o.epochs = 2;
  o.batch_size = 4;
  o.n_critic = 2;
  o.cells = kCells;
  return o;
}

std::vector<float> weights_of(const Networks& n) {
  std::vector<float> weights;
  for (const auto* m : {static_cast<const Module<float>*>(&n.g), static_cast<const Module<float>*>(&n.d)}) {
    for (const auto& p : m->parameters()) weights.insert(weights.end(), p.data(), p.data() + p.numel());
  }
  return weights;
}

// Copies the parameters and buffers of `from` into `to`, a module of the same shape.
void copy_state(const Module<float>& from, const Module<float>& to) {
  const NamedTensors<float> a = from.state();
  NamedTensors<float> b = to.state();  // handles onto its tensors
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].second.shape(), b[i].second.shape()) << a[i].first;
    std::copy_n(a[i].second.data(), a[i].second.numel(), b[i].second.data());
  }
}

TEST(GanTrainerTest, TinyRunHasFiniteLossesAndStops) {
  const GanTrainingSet set = synthetic_set(12);
  for (GanLoss loss : {GanLoss::kWassersteinGp, GanLoss::kDcgan}) {
    Networks n(loss);
    int reports = 0, checkpoints = 0;
    const GanTrainingResult r = train_gan(
        n.g, n.d, set, tiny_options(loss), {}, [&](const TrainingProgress&) { ++reports; }, {},
        [&](const TrainingProgress&, const GanResumeState& state) {
          ++checkpoints;
          EXPECT_EQ(state.critic.steps, 3 * checkpoints);
          EXPECT_FALSE(state.empty());
          EXPECT_FALSE(n.g.training());
        });
    EXPECT_EQ(r.epochs_run, 2);
    EXPECT_EQ(r.critic_steps, 6);  // 12 samples / 4 per batch, 2 epochs
    EXPECT_EQ(r.generator_steps, 3);
    EXPECT_EQ(reports, 2);
    EXPECT_EQ(checkpoints, 2);
    for (const char* k : {"critic_loss", "wasserstein", "gradient_penalty", "generator_loss"}) {
      EXPECT_TRUE(std::isfinite(r.history.back().metrics.at(k))) << k;
    }
    EXPECT_EQ(r.history.back().metrics.at("mismatch_gap"), 0.0);  // off: no extra pass
    EXPECT_EQ(r.history.back().metrics.at("aux_accuracy_fake"), 0.0);
    EXPECT_FALSE(n.g.training());
    EXPECT_FALSE(n.d.training());
    std::stop_source stop;
    stop.request_stop();
    const GanTrainingResult stopped = train_gan(n.g, n.d, set, tiny_options(loss), {}, {}, stop.get_token());
    EXPECT_TRUE(stopped.stopped);
    EXPECT_EQ(stopped.critic_steps, 0);
  }
}

// The critic's passes run as concurrent tasks: the same seed and thread count
// still give the same weights, bit for bit, with three scored passes (the
// mismatch term), the penalty and the auxiliary classifier.
TEST(GanTrainerTest, SameSeedAndThreadCountGiveTheSameWeights) {
  const int threads = num_threads();
  set_num_threads(2);
  const GanTrainingSet set = synthetic_set(24);
  GanTrainerOptions o = tiny_options();
  o.batch_size = 8;
  o.mismatch_weight = 0.5;
  o.aux_classifier_weight = 1;
  std::vector<std::vector<float>> runs;
  for (int run = 0; run < 2; ++run) {
    Networks n(GanLoss::kWassersteinGp);
    train_gan(n.g, n.d, set, o);
    runs.push_back(weights_of(n));
  }
  set_num_threads(threads);
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(GanTrainerTest, OptimizerStateRoundTripsThroughACheckpointAndResumes) {
  const GanTrainingSet set = synthetic_set(12);
  GanTrainerOptions o = tiny_options();
  o.epochs = 1;
  o.n_critic = 1;
  Networks n(GanLoss::kWassersteinGp);
  GanResumeState saved;
  train_gan(n.g, n.d, set, o, {}, {}, {}, [&](const TrainingProgress&, const GanResumeState& s) { saved = s; });
  ASSERT_EQ(saved.critic.steps, 3);
  ASSERT_EQ(saved.generator.steps, 3);

  // Through a checkpoint file's bytes.
  Checkpoint c;
  c.metadata["model.kind"] = "test";
  saved.append_to(c);
  const Checkpoint parsed = parse_checkpoint(serialize_checkpoint(c), "training.ckpt");
  const GanResumeState loaded = GanResumeState::from_checkpoint(parsed);
  EXPECT_EQ(loaded.critic.steps, 3);
  ASSERT_EQ(loaded.critic.first_moments.size(), saved.critic.first_moments.size());
  for (std::size_t i = 0; i < loaded.critic.second_moments.size(); ++i) {
    EXPECT_EQ(loaded.critic.second_moments[i].first, saved.critic.second_moments[i].first);
    EXPECT_TRUE((loaded.critic.second_moments[i].second.vec() == saved.critic.second_moments[i].second.vec()).all());
  }
  EXPECT_TRUE(GanResumeState::from_checkpoint(Checkpoint{}).empty());

  // Restored into a fresh optimizer: the same moments and step count.
  Adam<float> adam(n.d.parameters(), {});
  restore_adam_state(loaded.critic, n.d, adam);
  EXPECT_EQ(adam.steps(), 3);
  EXPECT_TRUE((adam.second_moments().front().vec() == saved.critic.second_moments.front().second.vec()).all());
  EXPECT_GT(adam.second_moments().front().vec().abs().maxCoeff(), 0.f);

  // A resumed run with the state differs from one that restarts Adam.
  Networks with_state(GanLoss::kWassersteinGp), without_state(GanLoss::kWassersteinGp);
  for (Networks* copy : {&with_state, &without_state}) {
    copy_state(n.g, copy->g);
    copy_state(n.d, copy->d);
  }
  GanTrainerOptions resumed = o;
  resumed.resume_from = loaded;
  train_gan(with_state.g, with_state.d, set, resumed);
  train_gan(without_state.g, without_state.d, set, o);
  EXPECT_NE(weights_of(with_state), weights_of(without_state));

  // Malformed states are refused, naming what is wrong.
  Checkpoint partial;
  GanResumeState half = saved;
  half.critic = AdamState{};
  half.append_to(partial);
  EXPECT_THROW(GanResumeState::from_checkpoint(partial), CheckpointError);
  Checkpoint bad_steps = c;
  bad_steps.metadata["optimizer.critic.steps"] = "three";
  EXPECT_THROW(GanResumeState::from_checkpoint(bad_steps), CheckpointError);
  AdamState wrong = loaded.critic;
  wrong.first_moments.pop_back();
  EXPECT_THROW(restore_adam_state(wrong, n.d, adam), CheckpointError);
}

// With the auxiliary classifier on and critic steps per generator step that
// carry over from one epoch to the next, a run of one epoch resumed through
// its checkpoint for two more ends with the weights of one run of three;
// without the classifier and the draws (the old checkpoints' state) it
// does not.
TEST(GanTrainerTest, ARunResumedFromItsStateEqualsOneRunOfAllItsEpochs) {
  const GanTrainingSet set = synthetic_set(12);  // 3 critic steps per epoch
  GanTrainerOptions o = tiny_options();
  o.n_critic = 2;
  o.aux_classifier_weight = 0.5;
  o.epochs = 3;
  Networks whole(GanLoss::kWassersteinGp);
  train_gan(whole.g, whole.d, set, o);

  GanTrainerOptions first = o;
  first.epochs = 1;
  Networks part(GanLoss::kWassersteinGp);
  GanResumeState saved;
  train_gan(part.g, part.d, set, first, {}, {}, {},
            [&](const TrainingProgress&, const GanResumeState& s) { saved = s; });
  ASSERT_TRUE(saved.has_auxiliary());
  ASSERT_TRUE(saved.draws.has_value());
  EXPECT_EQ(saved.critic_steps_since_generator, 1);  // 3 steps: one generator step after the second
  Checkpoint c;
  saved.append_to(c);
  const GanResumeState loaded = GanResumeState::from_checkpoint(parse_checkpoint(serialize_checkpoint(c), "t.ckpt"));
  ASSERT_EQ(loaded.auxiliary_weights.size(), saved.auxiliary_weights.size());
  EXPECT_TRUE(loaded.draws == saved.draws);

  // The weights after `options` continue a copy of the first epoch's networks.
  const auto continued = [&](const GanTrainerOptions& options) {
    Networks copy(GanLoss::kWassersteinGp);
    copy_state(part.g, copy.g);
    copy_state(part.d, copy.d);
    train_gan(copy.g, copy.d, set, options);
    return weights_of(copy);
  };
  GanTrainerOptions rest = o;
  rest.epochs = 2;
  rest.resume_from = loaded;
  EXPECT_EQ(continued(rest), weights_of(whole));
  GanTrainerOptions partial = rest;
  partial.resume_from.auxiliary_weights.clear();
  partial.resume_from.auxiliary = AdamState{};
  partial.resume_from.draws.reset();
  EXPECT_NE(continued(partial), weights_of(whole));

  // Malformed states are refused, naming what is wrong.
  Checkpoint no_moments = c;
  std::erase_if(no_moments.tensors, [](const auto& t) { return t.first.rfind("optimizer.auxiliary.", 0) == 0; });
  no_moments.metadata.erase("optimizer.auxiliary.steps");
  EXPECT_THAT(error_of([&] { GanResumeState::from_checkpoint(no_moments); }), HasSubstr("must come together"));
  Checkpoint no_count = c;
  no_count.metadata.erase("resume.critic_steps_since_generator");
  EXPECT_THAT(error_of([&] { GanResumeState::from_checkpoint(no_count); }), HasSubstr("must come together"));
  Checkpoint bad_draws = c;
  bad_draws.metadata["resume.draws"] = "seven";
  EXPECT_THAT(error_of([&] { GanResumeState::from_checkpoint(bad_draws); }), HasSubstr("random stream"));
  Checkpoint no_order = c;
  no_order.metadata.erase("resume.order");
  EXPECT_THAT(error_of([&] { GanResumeState::from_checkpoint(no_order); }), HasSubstr("'resume.order' is missing"));
  GanTrainerOptions shuffled = rest;
  shuffled.resume_from.order.back() = 99;
  Networks other(GanLoss::kWassersteinGp);
  EXPECT_THAT(error_of([&] { train_gan(other.g, other.d, set, shuffled); }), HasSubstr("not a permutation"));
}

// A term of weight 0 is never computed and reports 0, and leaves the run as
// it is without it; a weighted term sees each generated batch with its
// condition rows, reports its unweighted mean and changes the generator.
TEST(GanTrainerTest, GeneratorLossTermsAreWeightedReportedOrSkipped) {
  const GanTrainingSet set = synthetic_set(12);
  const GanTrainerOptions o = tiny_options();
  int skipped_calls = 0;
  const GeneratorLossTerm skipped{"skipped", 0, [&](const TensorF& g, const TensorF&) {
                                    ++skipped_calls;
                                    return mean(g);
                                  }};
  Networks plain(GanLoss::kWassersteinGp), with_skipped(GanLoss::kWassersteinGp);
  train_gan(plain.g, plain.d, set, o);
  const GanTrainingResult r = train_gan(with_skipped.g, with_skipped.d, set, o, {skipped});
  EXPECT_EQ(skipped_calls, 0);
  EXPECT_EQ(r.history.back().metrics.at("skipped"), 0.0);
  EXPECT_EQ(weights_of(plain), weights_of(with_skipped));

  std::vector<double> values;
  const GeneratorLossTerm energy{"energy", 0.5, [&](const TensorF& g, const TensorF& y) {
                                   EXPECT_EQ(g.shape(), (Shape{4, 32, 48}));
                                   EXPECT_EQ(y.shape(), (Shape{4, kCells}));
                                   EXPECT_FLOAT_EQ(y.vec().sum(), 4.f);  // one-hot rows of the set
                                   const TensorF value = mean(mul(g, g));
                                   values.push_back(static_cast<double>(value.item()));
                                   return value;
                                 }};
  Networks weighted(GanLoss::kWassersteinGp);
  const GanTrainingResult w = train_gan(weighted.g, weighted.d, set, o, {skipped, energy});
  ASSERT_EQ(values.size(), 3u);  // one per generator step
  // Generator steps after critic steps 2, 4 and 6: one in epoch 1, two in epoch 2.
  EXPECT_EQ(w.history.front().metrics.at("energy"), values[0]);
  EXPECT_EQ(w.history.back().metrics.at("energy"), (values[1] + values[2]) / 2);
  EXPECT_NE(weights_of(plain), weights_of(weighted));
}

TEST(GanTrainerTest, UnusableOptionsAreRefused) {
  const GanTrainingSet set = synthetic_set(12), unconditional_set = synthetic_set(12, false);
  Networks n(GanLoss::kWassersteinGp), unconditional(GanLoss::kWassersteinGp, 0);
  auto refusal = [](Networks& nets, const GanTrainingSet& data, const GanTrainerOptions& options,
                    const std::vector<GeneratorLossTerm>& terms = {}) {
    return error_of([&] { train_gan(nets.g, nets.d, data, options, terms); });
  };
  GanTrainerOptions o = tiny_options();
  o.mismatch_weight = 0.5;
  EXPECT_THAT(refusal(unconditional, unconditional_set, o), HasSubstr("mismatch_weight needs a conditional model"));
  GanTrainingSet one_cell = set;
  std::fill(one_cell.cells.begin(), one_cell.cells.end(), 0);
  EXPECT_THAT(refusal(n, one_cell, o), HasSubstr("at least two label cells"));
  o.mismatch_margin = 1;
  o.loss = GanLoss::kDcgan;
  EXPECT_THAT(refusal(n, set, o), HasSubstr("mismatch_margin is for the WGAN-GP"));

  o = tiny_options();
  o.aux_classifier_weight = 1;
  EXPECT_THAT(refusal(unconditional, unconditional_set, o), HasSubstr("aux_classifier_weight needs a conditional"));
  o.cells = 2;
  EXPECT_THAT(refusal(n, set, o), HasSubstr("cell in [0, cells)"));

  o = tiny_options();
  EXPECT_THAT(refusal(n, unconditional_set, o), HasSubstr("condition vectors do not match"));
  EXPECT_THAT(refusal(unconditional, set, o), HasSubstr("condition vectors do not match"));
  EXPECT_THAT(refusal(n, GanTrainingSet{}, o), HasSubstr("empty or malformed"));
  EXPECT_THAT(refusal(n, set, o, {{"negative", -1, [](const TensorF& g, const TensorF&) { return mean(g); }}}),
              HasSubstr("negative: its weight must be 0 or more"));
  o.epochs = 0;
  EXPECT_THAT(refusal(n, set, o), HasSubstr("epochs must be at least 1"));
  EXPECT_EQ(weights_of(n), weights_of(Networks(GanLoss::kWassersteinGp)));  // nothing was trained
}

}  // namespace
}  // namespace motion
