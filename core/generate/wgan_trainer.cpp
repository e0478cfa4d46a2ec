#include "core/generate/wgan_trainer.h"

#include <algorithm>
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
#include "core/generate/roughness_loss.h"
#include "core/generate/scene_condition.h"
#include "core/generate/scene_loss.h"
#include "core/generate/torso_clearance_loss.h"
#include "core/mocap/dataset/splits.h"
#include "core/mocap/naming/markers.h"
#include "core/models/critic_passes.h"
#include "core/ops/ops.h"
#include "core/optim/optimizer.h"
#include "core/parallel/map_keeping_rejections.h"
#include "core/parallel/thread_pool.h"
#include "core/tensor/storage.h"

namespace motion {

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

// The loss terms train_gan uses, checked once.
struct GanSettings {
  bool dcgan = false, mismatch = false, auxiliary = false, foot_contact = false, scene = false, clearance = false,
       roughness = false;
  float w_mismatch = 0, margin = 0, w_aux = 0, w_foot = 0, w_scene = 0, w_clearance = 0, w_roughness = 0, lambda = 0;
  MarkerRoughness real_roughness{};
};

// Every training option the hyperparameter table describes, against its range there.
void check_training_ranges(const GanTrainingOptions& options) {
  for (const GanHyperparameter& h : kGanHyperparameters) {
    double value = 0;
    if (!with_training_member(options, h.name, [&value](const auto& member) { value = static_cast<double>(member); })) {
      continue;
    }
    try {
      check_gan_hyperparameter(h, value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("train_gan: " + std::string(h.name) + " " + e.what());
    }
  }
}

GanSettings check_gan_options(const GeneratorModel& model, const GanTrainingSet& data,
                              const GanTrainingOptions& options) {
  const int64_t n = data.size();
  const int64_t c = model.schema().dim();
  if (n == 0 || !data.x.defined() || data.x.shape().size() != 3 || data.x.shape()[0] != n) {
    throw std::invalid_argument("train_gan: empty or malformed training set");
  }
  if ((c > 0) != data.y.defined() || (c > 0 && (data.y.shape()[0] != n || data.y.shape()[1] != c))) {
    throw std::invalid_argument(
        "train_gan: condition vectors do not match the model's schema (c = " + std::to_string(c) + ")");
  }
  check_training_ranges(options);
  GanSettings s;
  s.mismatch = options.mismatch_weight > 0;
  if (s.mismatch) {
    if (c == 0) throw std::invalid_argument("train_gan: mismatch_weight needs a conditional model");
    const std::set<int64_t> distinct(data.cells.begin(), data.cells.end());
    if (distinct.size() < 2) throw std::invalid_argument("train_gan: mismatch_weight needs at least two label cells");
  }
  s.w_mismatch = static_cast<float>(options.mismatch_weight);
  s.dcgan = model.variant() == GanVariant::kDcgan;
  if (options.mismatch_margin > 0 && s.dcgan) {
    throw std::invalid_argument("train_gan: mismatch_margin is for the WGAN-GP variants");
  }
  s.margin = static_cast<float>(options.mismatch_margin);
  s.auxiliary = options.aux_classifier_weight > 0;
  if (s.auxiliary && c == 0) throw std::invalid_argument("train_gan: aux_classifier_weight needs a conditional model");
  s.w_aux = static_cast<float>(options.aux_classifier_weight);
  s.foot_contact = options.foot_contact_weight > 0;
  if (s.foot_contact && model.normalization.features() != kFeatureCount) {
    throw std::invalid_argument("train_gan: foot_contact_weight needs the model's normalisation");
  }
  s.w_foot = static_cast<float>(options.foot_contact_weight);
  s.scene = options.scene_weight > 0;
  if (s.scene &&
      (model.schema().scene_inputs().size() != kSceneInputs || model.normalization.features() != kFeatureCount)) {
    throw std::invalid_argument("train_gan: scene_weight needs a generator with scene inputs and its normalisation");
  }
  s.w_scene = static_cast<float>(options.scene_weight);
  s.clearance = options.clearance_weight > 0;
  if (s.clearance && model.normalization.features() != kFeatureCount) {
    throw std::invalid_argument("train_gan: clearance_weight needs the model's normalisation");
  }
  s.w_clearance = static_cast<float>(options.clearance_weight);
  s.roughness = options.roughness_weight > 0;
  if (s.roughness) {
    if (model.normalization.features() != kFeatureCount || data.x.size(1) < 3) {
      throw std::invalid_argument("train_gan: roughness_weight needs the model's normalisation and 3 frames or more");
    }
    s.real_roughness = marker_roughness(data.x, model.normalization);
    for (double& r : s.real_roughness) r = std::max(r, 1e-6);
  }
  s.w_roughness = static_cast<float>(options.roughness_weight);
  s.lambda = static_cast<float>(options.gp_lambda);
  return s;
}

// The networks, optimizers and data of one training run.
struct GanRun {
  const GeneratorModel& model;
  const GanTrainingSet& data;
  const GanSettings& settings;
  Generator<float>& g;
  Critic<float>& d;
  Adam<float>& g_opt;
  Adam<float>& d_opt;
  std::optional<Critic<float>>& aux;
  std::optional<Adam<float>>& aux_opt;
  Rng& rng;
  int64_t batch = 0;
};

// Sums over one epoch's steps, for its progress report.
struct EpochSums {
  double loss = 0, w = 0, gp = 0, g = 0, mismatch = 0, aux_real = 0, aux_fake = 0, foot = 0, scene = 0, clearance = 0,
         roughness = 0;
  int64_t critic_steps = 0, generator_steps = 0;
};

// The critic loss of the variant on one batch's passes (scores: real, fake, mismatched real).
TensorF critic_loss(const GanSettings& s, const CriticPassResults<float>& passes, float real_label) {
  const TensorF& d_real = passes.scores[0];
  const TensorF& d_fake = passes.scores[1];
  if (s.dcgan) {
    TensorF fake_term = bce_with_logits(d_fake, TensorF::zeros(d_fake.shape()));
    if (s.mismatch) {
      const TensorF& d_mismatch = passes.scores[2];
      fake_term = add(mul_scalar(fake_term, 1 - s.w_mismatch),
                      mul_scalar(bce_with_logits(d_mismatch, TensorF::zeros(d_mismatch.shape())), s.w_mismatch));
    }
    return add(bce_with_logits(d_real, TensorF::full(d_real.shape(), real_label)), fake_term);
  }
  TensorF fake_term = mean(d_fake);
  if (s.mismatch && s.margin > 0) {
    // Hinge: push D(real, y) above D(real, y') by the margin, no further.
    const TensorF short_of_margin = relu(add_scalar(sub(passes.scores[2], d_real), s.margin));
    fake_term = add(fake_term, mul_scalar(mean(short_of_margin), s.w_mismatch));
  } else if (s.mismatch) {
    fake_term = add(mul_scalar(fake_term, 1 - s.w_mismatch), mul_scalar(mean(passes.scores[2]), s.w_mismatch));
  }
  return add(sub(fake_term, mean(d_real)), mul_scalar(passes.penalty, s.lambda));
}

// One critic step on the batch `rows` (and the auxiliary classifier's, when on).
void critic_step(GanRun& run, const std::vector<int64_t>& rows, float real_label, EpochSums& sums) {
  const GanSettings& s = run.settings;
  const int64_t c = run.model.schema().dim();
  const TensorF real = rows_of(run.data.x, rows);
  const TensorF y = c > 0 ? rows_of(run.data.y, rows) : TensorF();
  TensorF fake;
  {
    NoGradGuard no_grad;
    fake = run.g.forward(normal_tensor({run.batch, run.model.z_dim()}, run.rng), y);
  }
  std::vector<CriticPassInput<float>> inputs{{real, y}, {fake, y}};
  if (s.mismatch) inputs.push_back({real, rows_of(run.data.y, wrong_rows_for(run.data, rows, run.rng))});
  PenaltyInputs<float> penalty;
  if (!s.dcgan) {
    TensorF eps = TensorF::empty({run.batch, 1, 1});
    for (int64_t i = 0; i < run.batch; ++i) eps.data()[i] = static_cast<float>(uniform01(run.rng));
    penalty = {real, fake, y, eps};
  }
  const CriticPassResults<float> passes = run_critic_passes(run.d, inputs, penalty);
  const TensorF loss = critic_loss(s, passes, real_label);
  run.d_opt.zero_grad();
  backward(loss);
  run.d_opt.step();
  ++sums.critic_steps;
  sums.loss += static_cast<double>(loss.item());
  const double real_score = static_cast<double>(mean(passes.scores[0]).item());
  sums.w += real_score - static_cast<double>(mean(passes.scores[1]).item());
  if (passes.penalty.defined()) sums.gp += static_cast<double>(passes.penalty.item());
  if (s.mismatch) sums.mismatch += real_score - static_cast<double>(mean(passes.scores[2]).item());
  if (s.auxiliary) {
    const TensorF aux_loss = cross_entropy(run.aux->forward(real, TensorF()), cells_of(run.data, rows));
    run.aux_opt->zero_grad();
    backward(aux_loss);
    run.aux_opt->step();
    sums.aux_real += static_cast<double>(aux_loss.item());
  }
}

// One generator step: the adversarial loss of the variant, plus the auxiliary
// and foot-contact terms when on.
void generator_step(GanRun& run, EpochSums& sums) {
  const GanSettings& s = run.settings;
  const int64_t c = run.model.schema().dim();
  TensorF gy;
  std::vector<int64_t> label_rows;
  if (c > 0) {
    for (int64_t i = 0; i < run.batch; ++i) {
      label_rows.push_back(static_cast<int64_t>(uniform_index(run.rng, run.data.size())));
    }
    gy = rows_of(run.data.y, label_rows);
  }
  const TensorF generated = run.g.forward(normal_tensor({run.batch, run.model.z_dim()}, run.rng), gy);
  const TensorF score = run.d.forward(generated, gy);
  TensorF g_loss = s.dcgan ? bce_with_logits(score, TensorF::ones(score.shape())) : neg(mean(score));
  if (s.auxiliary) {
    const std::vector<int64_t> asked = cells_of(run.data, label_rows);
    const TensorF logits = run.aux->forward(generated, TensorF());
    g_loss = add(g_loss, mul_scalar(cross_entropy(logits, asked), s.w_aux));
    sums.aux_fake += accuracy_against(logits, asked);
  }
  if (s.foot_contact) {
    const TensorF sliding = foot_contact_loss(generated, run.model.normalization);
    g_loss = add(g_loss, mul_scalar(sliding, s.w_foot));
    sums.foot += static_cast<double>(sliding.item());
  }
  if (s.scene) {
    const TensorF off = scene_end_loss(generated, gy, run.model.schema(), run.model.normalization);
    g_loss = add(g_loss, mul_scalar(off, s.w_scene));
    sums.scene += static_cast<double>(off.item());
  }
  if (s.clearance) {
    const TensorF inside = torso_clearance_loss(generated, run.model.normalization);
    g_loss = add(g_loss, mul_scalar(inside, s.w_clearance));
    sums.clearance += static_cast<double>(inside.item());
  }
  if (s.roughness) {
    const TensorF excess = roughness_excess_loss(generated, run.model.normalization, s.real_roughness);
    g_loss = add(g_loss, mul_scalar(excess, s.w_roughness));
    sums.roughness += static_cast<double>(excess.item());
  }
  run.g_opt.zero_grad();
  backward_into(g_loss, run.g.parameters());  // the critic's (and auxiliary's) weight gradients would go unused
  run.g_opt.step();
  ++sums.generator_steps;
  sums.g += static_cast<double>(g_loss.item());
}

// The epoch's means as train_gan reports them.
TrainingProgress epoch_progress(int epoch, const GanTrainingOptions& options, const GanSettings& s,
                                const EpochSums& sums, const GanTrainingResult& result, double elapsed_s,
                                double epoch_start_s) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  TrainingProgress p;
  p.epoch = epoch;
  p.epochs = options.epochs;
  p.step = result.generator_steps;
  p.elapsed_s = elapsed_s;
  p.eta_s = estimate_remaining_s(p.elapsed_s, epoch, options.epochs);
  const auto k = static_cast<double>(sums.critic_steps);
  const auto g = static_cast<double>(sums.generator_steps);
  p.metrics["critic_loss"] = sums.loss / k;
  p.metrics["wasserstein"] = sums.w / k;
  p.metrics["gradient_penalty"] = sums.gp / k;
  p.metrics["mismatch_gap"] = sums.mismatch / k;
  p.metrics["aux_loss_real"] = sums.aux_real / k;
  p.metrics["aux_accuracy_fake"] = !s.auxiliary ? 0.0 : g > 0 ? sums.aux_fake / g : kNaN;
  p.metrics["foot_contact_loss"] = g > 0 ? sums.foot / g : kNaN;
  p.metrics["scene_end_loss"] = g > 0 ? sums.scene / g : kNaN;
  p.metrics["torso_clearance_loss"] = g > 0 ? sums.clearance / g : kNaN;
  p.metrics["roughness_excess"] = g > 0 ? sums.roughness / g : kNaN;
  p.metrics["generator_loss"] = g > 0 ? sums.g / g : kNaN;
  p.metrics["critic_steps"] = static_cast<double>(result.critic_steps);
  p.metrics["seconds_per_critic_step"] = (p.elapsed_s - epoch_start_s) / k;
  return p;
}

// The auxiliary classifier: the critic's shape, no condition input, one logit per cell.
void make_auxiliary(const GeneratorModel& model, const GanTrainingOptions& options, const AdamOptions& adam,
                    std::optional<Critic<float>>& aux, std::optional<Adam<float>>& aux_opt) {
  CriticConfig config = model.critic().config();
  config.cond_dim = 0;
  config.batch_norm = false;
  config.outputs = model.schema().cell_count();
  Rng aux_init(options.seed ^ 0x61757863u);  // "auxc": its own stream, the GAN's draws are unchanged
  aux.emplace(config, aux_init);
  aux->set_training(true);
  aux_opt.emplace(aux->parameters(), adam);
}

}  // namespace

GanTrainingResult train_gan(GeneratorModel& model, const GanTrainingSet& data, const GanTrainingOptions& options,
                            const TrainingCallback& progress, std::stop_token stop,
                            const std::function<void(const TrainingProgress&, const GanOptimizerState&)>& on_epoch) {
  const GanSettings settings = check_gan_options(model, data, options);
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
  Rng rng(options.seed);
  std::optional<Critic<float>> aux;
  std::optional<Adam<float>> aux_opt;
  if (settings.auxiliary) make_auxiliary(model, options, adam, aux, aux_opt);
  const int64_t n = data.size();
  GanRun run{model, data, settings, g, d, g_opt, d_opt, aux, aux_opt, rng, std::min(options.batch_size, n)};
  const int64_t batches_per_epoch = std::max<int64_t>(1, n / run.batch);
  std::vector<int64_t> order(static_cast<std::size_t>(n));
  for (int64_t i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;

  GanTrainingResult result;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&start] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  int since_generator = 0;
  for (int epoch = 1; epoch <= options.epochs && !result.stopped; ++epoch) {
    portable_shuffle(order, rng);
    EpochSums sums;
    const double epoch_start = elapsed();
    for (int64_t b = 0; b < batches_per_epoch; ++b) {
      if (stop.stop_requested() || (options.max_critic_steps > 0 && result.critic_steps >= options.max_critic_steps)) {
        result.stopped = true;
        break;
      }
      const std::vector<int64_t> rows(order.begin() + b * run.batch, order.begin() + (b + 1) * run.batch);
      critic_step(run, rows, static_cast<float>(options.real_label), sums);
      ++result.critic_steps;
      if (++since_generator < options.n_critic) continue;
      since_generator = 0;
      generator_step(run, sums);
      ++result.generator_steps;
    }
    if (sums.critic_steps == 0) break;
    if (result.stopped && sums.critic_steps < batches_per_epoch) break;  // a partial epoch is not reported
    result.epochs_run = epoch;
    const TrainingProgress p = epoch_progress(epoch, options, settings, sums, result, elapsed(), epoch_start);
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
