#include "core/generate/wgan_trainer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>

#include "core/autograd/engine.h"
#include "core/autograd/grad_mode.h"
#include "core/classify/classification_preprocessing.h"
#include "core/generate/foot_contact_loss.h"
#include "core/mocap/markers.h"
#include "core/mocap/splits.h"
#include "core/models/critic_passes.h"
#include "core/ops/ops.h"
#include "core/optim/optimizer.h"
#include "core/parallel/map_keeping_rejections.h"
#include "core/parallel/thread_pool.h"
#include "core/tensor/storage.h"

namespace motion {

SynthesisCorpus prepare_synthesis_corpus(const std::vector<Trial>& trials,
                                         const std::function<void(std::size_t, std::size_t)>& progress) {
  const ClassificationPreprocessing preprocessing;
  auto r = map_keeping_rejections<SynthesisTrial>(
      trials,
      [&preprocessing](const Trial& t) {
        const PreparedSequence p = prepare_for_classification(t, preprocessing);
        const SynthesisSample s = sample_synthesis(p.canonical, p.window);
        FeatureMatrix f = to_feature_matrix(s.sequence);
        if (!f.allFinite()) throw std::invalid_argument("gap left in the synthesis-sampled frames");
        if (!(s.duration_s > 0)) throw std::invalid_argument("motion window of zero duration");
        return SynthesisTrial{t.id, t.labels, std::move(f), s.duration_s, rotation_pivot(p.canonical)};
      },
      progress);
  return SynthesisCorpus{std::move(r.kept), std::move(r.rejected)};
}

SynthesisSplit split_synthesis_corpus(const SynthesisCorpus& corpus, const std::vector<std::string>& held_out) {
  SynthesisSplit split;
  split.held_out = held_out;
  const std::set<std::string> out(held_out.begin(), held_out.end());
  for (const auto& t : corpus.trials) (out.count(t.labels.participant) ? split.test : split.train).push_back(&t);
  return split;
}

SynthesisSplit split_synthesis_corpus(const SynthesisCorpus& corpus, int held_out_participants, uint64_t seed) {
  if (held_out_participants <= 0) return split_synthesis_corpus(corpus, std::vector<std::string>{});
  std::vector<std::string> participants;
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < corpus.trials.size(); ++i) {
    participants.push_back(corpus.trials[i].labels.participant);
    indices.push_back(i);
  }
  std::vector<std::string> chosen;
  leave_participants_out(participants, indices, static_cast<std::size_t>(held_out_participants), seed, &chosen);
  return split_synthesis_corpus(corpus, chosen);
}

GanTrainingSet build_gan_training_set(const std::vector<const SynthesisTrial*>& trials, const ConditionSchema& schema,
                                      const AugmentationOptions& augmentation, uint64_t seed,
                                      FeatureNormalization& normalization) {
  if (trials.empty()) throw std::invalid_argument("build_gan_training_set: no training trials");
  std::vector<FeatureMatrix> features;
  GanTrainingSet set;
  std::vector<std::vector<float>> conditions;
  for (std::size_t k = 0; k < trials.size(); ++k) {
    const SynthesisTrial& t = *trials[k];
    ConditionLabels labels;
    try {
      labels = schema.labels_of(t.labels);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("trial '" + t.id + "': " + e.what());
    }
    const std::vector<float> y = schema.encode(labels);
    const int64_t cell = schema.cell_index(labels);
    const Trial window =
        from_feature_matrix(t.features, static_cast<double>(t.features.rows() - 1) / t.duration_s, t.id);
    Rng rng(derive_seed(seed, k));
    const int copies = std::max(1, augmentation.copies);
    for (int copy = 0; copy < copies; ++copy) {
      const AugmentationParams params = draw_augmentation(rng, augmentation);
      if (copy == 0 && (augmentation.keep_original || copies == 1)) {
        features.push_back(t.features);
      } else {
        features.push_back(to_feature_matrix(apply_augmentation(window, params, t.rotation_pivot)));
      }
      conditions.push_back(y);
      set.cells.push_back(cell);
    }
  }
  if (normalization.features() == 0) normalization = FeatureNormalization::fit(features);
  const auto n = static_cast<int64_t>(features.size());
  const int64_t frames = features.front().rows();
  set.x = TensorF::empty({n, frames, kFeatureCount});
  for (int64_t i = 0; i < n; ++i) {
    float* dst = set.x.data() + i * frames * kFeatureCount;
    std::copy_n(features[static_cast<std::size_t>(i)].data(), frames * kFeatureCount, dst);
    normalization.apply(dst, frames);
  }
  const int64_t c = schema.dim();
  if (c > 0) {
    set.y = TensorF::empty({n, c});
    for (int64_t i = 0; i < n; ++i) {
      std::copy_n(conditions[static_cast<std::size_t>(i)].data(), c, set.y.data() + i * c);
    }
  }
  return set;
}

DurationModel fit_duration_model(const std::vector<const SynthesisTrial*>& trials, const ConditionSchema& schema,
                                 const FeatureNormalization* normalization) {
  std::vector<int64_t> cells;
  std::vector<double> durations;
  std::set<std::string> participants;
  for (const SynthesisTrial* t : trials) {
    cells.push_back(schema.cell_index(schema.labels_of(t->labels)));
    durations.push_back(t->duration_s);
    participants.insert(t->labels.participant);
  }
  DurationModel model = DurationModel::fit(cells, durations, schema.cell_count());
  if (!normalization || participants.size() < 2) return model;
  std::vector<FeatureMatrix> normalised;
  normalised.reserve(trials.size());
  for (const SynthesisTrial* t : trials) {
    normalised.push_back(normalization->applied(t->features));
    if (normalised.back().size() != kDurationMotionValues) {
      throw std::invalid_argument("fit_duration_model: trial features are not 32 x 48");
    }
  }
  std::vector<DurationRegressionSample> samples;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    samples.push_back({normalised[i].data(), cells[i], durations[i], trials[i]->labels.participant});
  }
  model.set_motion_term(fit_duration_regression(samples, schema.cell_count()));
  return model;
}

namespace {

std::vector<int64_t> cells_of(const GanTrainingSet& data, const std::vector<int64_t>& rows) {
  std::vector<int64_t> cells;
  cells.reserve(rows.size());
  for (const int64_t row : rows) cells.push_back(data.cells[static_cast<std::size_t>(row)]);
  return cells;
}

// Share of rows whose predicted class is their cell.
double accuracy_against(const TensorF& logits, const std::vector<int64_t>& cells) {
  const std::vector<int64_t> predicted = predicted_classes(logits);
  int64_t right = 0;
  for (std::size_t i = 0; i < predicted.size(); ++i) right += predicted[i] == cells[i] ? 1 : 0;
  return static_cast<double>(right) / static_cast<double>(predicted.size());
}

// Rows of x (and y) as a batch.
TensorF rows_of(const TensorF& src, const std::vector<int64_t>& rows) {
  Shape shape = src.shape();
  int64_t row_size = 1;
  for (std::size_t d = 1; d < shape.size(); ++d) row_size *= shape[d];
  shape[0] = static_cast<int64_t>(rows.size());
  TensorF out = TensorF::empty(shape);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::copy_n(src.data() + rows[i] * row_size, row_size, out.data() + static_cast<int64_t>(i) * row_size);
  }
  return out;
}

TensorF normal_tensor(const Shape& shape, Rng& rng) {
  TensorF t = TensorF::empty(shape);
  for (int64_t i = 0; i < t.numel(); ++i) t.data()[i] = static_cast<float>(standard_normal(rng));
  return t;
}

// Each row's wrong condition for the mismatch term: a random sample from another cell.
std::vector<int64_t> wrong_rows_for(const GanTrainingSet& data, const std::vector<int64_t>& rows, Rng& rng) {
  const auto n = static_cast<uint64_t>(data.size());
  std::vector<int64_t> wrong_rows;
  for (const int64_t row : rows) {
    int64_t other = 0;
    do {
      other = static_cast<int64_t>(uniform_index(rng, n));
    } while (data.cells[static_cast<std::size_t>(other)] == data.cells[static_cast<std::size_t>(row)]);
    wrong_rows.push_back(other);
  }
  return wrong_rows;
}

// Puts both networks back into eval mode however train_gan exits.
struct EvalModeOnExit {
  GeneratorModel& model;
  ~EvalModeOnExit() {
    model.generator().set_training(false);
    model.critic().set_training(false);
  }
};

}  // namespace

GanTrainingResult train_gan(GeneratorModel& model, const GanTrainingSet& data, const GanTrainingOptions& options,
                            const TrainingCallback& progress, std::stop_token stop,
                            const std::function<void(const TrainingProgress&, const GanOptimizerState&)>& on_epoch) {
  const int64_t n = data.size();
  const int64_t c = model.schema().dim();
  if (n == 0 || !data.x.defined() || data.x.shape().size() != 3 || data.x.shape()[0] != n) {
    throw std::invalid_argument("train_gan: empty or malformed training set");
  }
  if ((c > 0) != data.y.defined() || (c > 0 && (data.y.shape()[0] != n || data.y.shape()[1] != c))) {
    throw std::invalid_argument(
        "train_gan: condition vectors do not match the model's schema (c = " + std::to_string(c) + ")");
  }
  if (options.batch_size < 1 || options.n_critic < 1 || options.epochs < 0) {
    throw std::invalid_argument("train_gan: batch size and n_critic must be >= 1");
  }
  if (!(options.mismatch_weight >= 0 && options.mismatch_weight < 1)) {
    throw std::invalid_argument("train_gan: mismatch_weight must be in [0, 1)");
  }
  const bool mismatch = options.mismatch_weight > 0;
  if (mismatch) {
    if (c == 0) throw std::invalid_argument("train_gan: mismatch_weight needs a conditional model");
    const std::set<int64_t> distinct(data.cells.begin(), data.cells.end());
    if (distinct.size() < 2) throw std::invalid_argument("train_gan: mismatch_weight needs at least two label cells");
  }
  const float w_mismatch = static_cast<float>(options.mismatch_weight);
  const bool dcgan = model.variant() == GanVariant::kDcgan;
  if (!(options.mismatch_margin >= 0) || (options.mismatch_margin > 0 && dcgan)) {
    throw std::invalid_argument("train_gan: mismatch_margin must be >= 0 (and is for the WGAN-GP variants)");
  }
  const float margin = static_cast<float>(options.mismatch_margin);
  if (!(options.aux_classifier_weight >= 0) || !std::isfinite(options.aux_classifier_weight)) {
    throw std::invalid_argument("train_gan: aux_classifier_weight must be a finite number >= 0");
  }
  const bool auxiliary = options.aux_classifier_weight > 0;
  if (auxiliary && c == 0) throw std::invalid_argument("train_gan: aux_classifier_weight needs a conditional model");
  const float w_aux = static_cast<float>(options.aux_classifier_weight);
  if (!(options.foot_contact_weight >= 0) || !std::isfinite(options.foot_contact_weight)) {
    throw std::invalid_argument("train_gan: foot_contact_weight must be a finite number >= 0");
  }
  const bool foot_contact = options.foot_contact_weight > 0;
  if (foot_contact && model.normalization.features() != kFeatureCount) {
    throw std::invalid_argument("train_gan: foot_contact_weight needs the model's normalisation");
  }
  const float w_foot = static_cast<float>(options.foot_contact_weight);
  keep_freed_memory_in_the_heap();
  Generator<float>& g = model.generator();
  Critic<float>& d = model.critic();
  EvalModeOnExit eval_on_exit{model};
  g.set_training(true);
  d.set_training(true);
  const AdamOptions adam{options.learning_rate, options.beta1, options.beta2, 1e-8};
  Adam<float> g_opt(g.parameters(), adam);
  Adam<float> d_opt(d.parameters(), adam);
  if (!options.initial_optimizer.empty()) {
    restore_adam_state(options.initial_optimizer.generator, g, g_opt);
    restore_adam_state(options.initial_optimizer.critic, d, d_opt);
  }
  const float lambda = static_cast<float>(options.gp_lambda);

  Rng rng(options.seed);
  // The auxiliary classifier: the critic's shape, no condition input, one logit per cell.
  std::optional<Critic<float>> aux;
  std::optional<Adam<float>> aux_opt;
  if (auxiliary) {
    CriticConfig config = d.config();
    config.cond_dim = 0;
    config.batch_norm = false;
    config.outputs = model.schema().cell_count();
    Rng aux_init(options.seed ^ 0x61757863u);  // "auxc": its own stream, the GAN's draws are unchanged
    aux.emplace(config, aux_init);
    aux->set_training(true);
    aux_opt.emplace(aux->parameters(), adam);
  }
  const int64_t batch = std::min(options.batch_size, n);
  const int64_t batches_per_epoch = std::max<int64_t>(1, n / batch);
  std::vector<int64_t> order(static_cast<std::size_t>(n));
  for (int64_t i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;

  GanTrainingResult result;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&start] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const int64_t zd = model.z_dim();
  int since_generator = 0;
  for (int epoch = 1; epoch <= options.epochs && !result.stopped; ++epoch) {
    portable_shuffle(order, rng);
    double sum_loss = 0, sum_w = 0, sum_gp = 0, sum_g = 0, sum_mismatch = 0, sum_aux_real = 0, sum_aux_fake = 0,
           sum_foot = 0;
    int64_t critic_steps = 0, generator_steps = 0;
    const double epoch_start = elapsed();
    for (int64_t b = 0; b < batches_per_epoch; ++b) {
      if (stop.stop_requested() || (options.max_critic_steps > 0 && result.critic_steps >= options.max_critic_steps)) {
        result.stopped = true;
        break;
      }
      const std::vector<int64_t> rows(order.begin() + b * batch, order.begin() + (b + 1) * batch);
      const TensorF real = rows_of(data.x, rows);
      const TensorF y = c > 0 ? rows_of(data.y, rows) : TensorF();
      // ---- critic step
      TensorF fake;
      {
        NoGradGuard no_grad;
        fake = g.forward(normal_tensor({batch, zd}, rng), y);
      }
      std::vector<CriticPassInput<float>> inputs{{real, y}, {fake, y}};
      if (mismatch) inputs.push_back({real, rows_of(data.y, wrong_rows_for(data, rows, rng))});
      PenaltyInputs<float> penalty;
      if (!dcgan) {
        TensorF eps = TensorF::empty({batch, 1, 1});
        for (int64_t i = 0; i < batch; ++i) eps.data()[i] = static_cast<float>(uniform01(rng));
        penalty = {real, fake, y, eps};
      }
      CriticPassResults<float> passes = run_critic_passes(d, inputs, penalty);
      const TensorF d_real = passes.scores[0];
      const TensorF d_fake = passes.scores[1];
      const TensorF d_mismatch = mismatch ? passes.scores[2] : TensorF();
      TensorF loss;
      const TensorF gp = passes.penalty;
      if (dcgan) {
        TensorF fake_term = bce_with_logits(d_fake, TensorF::zeros(d_fake.shape()));
        if (mismatch) {
          fake_term = add(mul_scalar(fake_term, 1 - w_mismatch),
                          mul_scalar(bce_with_logits(d_mismatch, TensorF::zeros(d_mismatch.shape())), w_mismatch));
        }
        loss = add(bce_with_logits(d_real, TensorF::full(d_real.shape(), static_cast<float>(options.real_label))),
                   fake_term);
      } else {
        TensorF fake_term = mean(d_fake);
        if (mismatch && margin > 0) {
          // Hinge: push D(real, y) above D(real, y') by the margin, no further.
          const TensorF short_of_margin = relu(add_scalar(sub(d_mismatch, d_real), margin));
          fake_term = add(fake_term, mul_scalar(mean(short_of_margin), w_mismatch));
        } else if (mismatch) {
          fake_term = add(mul_scalar(fake_term, 1 - w_mismatch), mul_scalar(mean(d_mismatch), w_mismatch));
        }
        loss = add(sub(fake_term, mean(d_real)), mul_scalar(gp, lambda));
      }
      d_opt.zero_grad();
      backward(loss);
      d_opt.step();
      ++critic_steps;
      ++result.critic_steps;
      sum_loss += static_cast<double>(loss.item());
      sum_w += static_cast<double>(mean(d_real).item()) - static_cast<double>(mean(d_fake).item());
      if (gp.defined()) sum_gp += static_cast<double>(gp.item());
      if (mismatch) {
        sum_mismatch += static_cast<double>(mean(d_real).item()) - static_cast<double>(mean(d_mismatch).item());
      }
      if (auxiliary) {
        const TensorF aux_loss = cross_entropy(aux->forward(real, TensorF()), cells_of(data, rows));
        aux_opt->zero_grad();
        backward(aux_loss);
        aux_opt->step();
        sum_aux_real += static_cast<double>(aux_loss.item());
      }
      // ---- generator step every n_critic critic steps
      if (++since_generator < options.n_critic) continue;
      since_generator = 0;
      TensorF gy;
      std::vector<int64_t> label_rows;
      if (c > 0) {
        for (int64_t i = 0; i < batch; ++i) label_rows.push_back(static_cast<int64_t>(uniform_index(rng, n)));
        gy = rows_of(data.y, label_rows);
      }
      const TensorF generated = g.forward(normal_tensor({batch, zd}, rng), gy);
      const TensorF score = d.forward(generated, gy);
      TensorF g_loss = dcgan ? bce_with_logits(score, TensorF::ones(score.shape())) : neg(mean(score));
      if (auxiliary) {
        const std::vector<int64_t> asked = cells_of(data, label_rows);
        const TensorF logits = aux->forward(generated, TensorF());
        g_loss = add(g_loss, mul_scalar(cross_entropy(logits, asked), w_aux));
        sum_aux_fake += accuracy_against(logits, asked);
      }
      if (foot_contact) {
        const TensorF sliding = foot_contact_loss(generated, model.normalization);
        g_loss = add(g_loss, mul_scalar(sliding, w_foot));
        sum_foot += static_cast<double>(sliding.item());
      }
      g_opt.zero_grad();
      backward_into(g_loss, g.parameters());  // the critic's (and auxiliary's) weight gradients would go unused
      g_opt.step();
      ++generator_steps;
      ++result.generator_steps;
      sum_g += static_cast<double>(g_loss.item());
    }
    if (critic_steps == 0) break;
    if (result.stopped && critic_steps < batches_per_epoch) break;  // a partial epoch is not reported
    result.epochs_run = epoch;
    TrainingProgress p;
    p.epoch = epoch;
    p.epochs = options.epochs;
    p.step = result.generator_steps;
    p.elapsed_s = elapsed();
    p.eta_s = estimate_remaining_s(p.elapsed_s, epoch, options.epochs);
    const auto k = static_cast<double>(critic_steps);
    p.metrics["critic_loss"] = sum_loss / k;
    p.metrics["wasserstein"] = sum_w / k;
    p.metrics["gradient_penalty"] = sum_gp / k;
    p.metrics["mismatch_gap"] = sum_mismatch / k;
    p.metrics["aux_loss_real"] = sum_aux_real / k;
    p.metrics["aux_accuracy_fake"] = !auxiliary            ? 0.0
                                     : generator_steps > 0 ? sum_aux_fake / static_cast<double>(generator_steps)
                                                           : std::numeric_limits<double>::quiet_NaN();
    p.metrics["foot_contact_loss"] = generator_steps > 0 ? sum_foot / static_cast<double>(generator_steps)
                                                         : std::numeric_limits<double>::quiet_NaN();
    p.metrics["generator_loss"] =
        generator_steps > 0 ? sum_g / static_cast<double>(generator_steps) : std::numeric_limits<double>::quiet_NaN();
    p.metrics["critic_steps"] = static_cast<double>(result.critic_steps);
    p.metrics["seconds_per_critic_step"] = (p.elapsed_s - epoch_start) / k;
    result.history.push_back(p);
    if (progress) progress(p);
    if (on_epoch) {
      g.set_training(false);
      d.set_training(false);
      on_epoch(p, GanOptimizerState{capture_adam_state(g_opt, g), capture_adam_state(d_opt, d)});
      g.set_training(true);
      d.set_training(true);
    }
  }
  result.seconds = elapsed();
  return result;
}

}  // namespace motion
