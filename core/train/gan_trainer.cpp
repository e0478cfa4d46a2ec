#include "core/train/gan_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>

#include "core/autograd/engine.h"
#include "core/autograd/grad_mode.h"
#include "core/models/critic_passes.h"
#include "core/ops/ops.h"
#include "core/optim/optimizer.h"
#include "core/random/random.h"
#include "core/tensor/storage.h"

namespace motion {

namespace {

void require(bool ok, const std::string& problem) {
  if (!ok) throw std::invalid_argument("train_gan: " + problem);
}

// Every numeric option within its range.
void check_ranges(const GanTrainerOptions& o, const std::vector<GeneratorLossTerm>& terms) {
  const auto finite_at_least_0 = [](double v) { return std::isfinite(v) && v >= 0; };
  require(o.epochs >= 1, "epochs must be at least 1 (got " + std::to_string(o.epochs) + ")");
  require(o.batch_size >= 1, "batch_size must be at least 1 (got " + std::to_string(o.batch_size) + ")");
  require(o.n_critic >= 1, "n_critic must be at least 1 (got " + std::to_string(o.n_critic) + ")");
  require(std::isfinite(o.learning_rate) && o.learning_rate > 0, "learning_rate must be above 0");
  require(finite_at_least_0(o.gp_lambda), "gp_lambda must be 0 or more");
  require(o.max_critic_steps >= 0, "max_critic_steps must be 0 or more");
  require(o.mismatch_weight >= 0 && o.mismatch_weight < 1, "mismatch_weight must be in [0, 1)");
  require(finite_at_least_0(o.mismatch_margin), "mismatch_margin must be 0 or more");
  require(finite_at_least_0(o.aux_classifier_weight), "aux_classifier_weight must be 0 or more");
  for (const GeneratorLossTerm& term : terms) {
    require(finite_at_least_0(term.weight), term.metric + ": its weight must be 0 or more");
    require(term.weight == 0 || static_cast<bool>(term.loss), term.metric + ": a term with a weight needs its loss");
  }
}

void check_set(const Generator<float>& generator, const Critic<float>& critic, const GanTrainingSet& data) {
  const int64_t n = data.size();
  const int64_t c = generator.config().cond_dim;
  require(n > 0 && data.x.defined() && data.x.shape().size() == 3 && data.x.shape()[0] == n,
          "empty or malformed training set");
  require(critic.config().cond_dim == c, "the generator and the critic read conditions of different widths");
  require((c > 0) == data.y.defined() && (c == 0 || (data.y.shape()[0] == n && data.y.shape()[1] == c)),
          "condition vectors do not match the networks' condition input (c = " + std::to_string(c) + ")");
}

}  // namespace

void check_gan_training(const Generator<float>& generator, const Critic<float>& critic, const GanTrainingSet& data,
                        const GanTrainerOptions& options, const std::vector<GeneratorLossTerm>& terms) {
  check_set(generator, critic, data);
  check_ranges(options, terms);
  const bool conditional = generator.config().cond_dim > 0;
  if (options.mismatch_weight > 0) {
    require(conditional, "mismatch_weight needs a conditional model");
    const std::set<int64_t> distinct(data.cells.begin(), data.cells.end());
    require(distinct.size() >= 2, "mismatch_weight needs at least two label cells");
  }
  require(options.mismatch_margin == 0 || options.loss != GanLoss::kDcgan,
          "mismatch_margin is for the WGAN-GP variants");
  if (options.aux_classifier_weight > 0) {
    require(conditional, "aux_classifier_weight needs a conditional model");
    require(std::all_of(data.cells.begin(), data.cells.end(),
                        [&options](int64_t cell) { return cell >= 0 && cell < options.cells; }),
            "aux_classifier_weight needs every sample's cell in [0, cells)");
  }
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
  Generator<float>& g;
  Critic<float>& d;
  ~EvalModeOnExit() {
    g.set_training(false);
    d.set_training(false);
  }
};

// The loss terms train_gan uses, from its checked options.
struct GanSettings {
  bool dcgan = false, mismatch = false, auxiliary = false;
  float w_mismatch = 0, margin = 0, w_aux = 0, lambda = 0;
  std::vector<float> w_terms;  // each generator loss term's weight
};

GanSettings settings_of(const GanTrainerOptions& options, const std::vector<GeneratorLossTerm>& terms) {
  GanSettings s;
  s.dcgan = options.loss == GanLoss::kDcgan;
  s.mismatch = options.mismatch_weight > 0;
  s.w_mismatch = static_cast<float>(options.mismatch_weight);
  s.margin = static_cast<float>(options.mismatch_margin);
  s.auxiliary = options.aux_classifier_weight > 0;
  s.w_aux = static_cast<float>(options.aux_classifier_weight);
  s.lambda = static_cast<float>(options.gp_lambda);
  for (const GeneratorLossTerm& term : terms) s.w_terms.push_back(static_cast<float>(term.weight));
  return s;
}

// The networks, optimizers and data of one training run.
struct GanRun {
  const GanTrainingSet& data;
  const GanSettings& settings;
  const std::vector<GeneratorLossTerm>& terms;
  Generator<float>& g;
  Critic<float>& d;
  Adam<float>& g_opt;
  Adam<float>& d_opt;
  std::optional<Critic<float>>& aux;
  std::optional<Adam<float>>& aux_opt;
  Rng& rng;
  int64_t batch = 0;
  int64_t z_dim = 0, c = 0;
};

// Sums over one epoch's steps, for its progress report.
struct EpochSums {
  double loss = 0, w = 0, gp = 0, g = 0, mismatch = 0, aux_real = 0, aux_fake = 0;
  std::vector<double> terms;  // each generator loss term's values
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
  const TensorF real = rows_of(run.data.x, rows);
  const TensorF y = run.c > 0 ? rows_of(run.data.y, rows) : TensorF();
  TensorF fake;
  {
    NoGradGuard no_grad;
    fake = run.g.forward(normal_tensor({run.batch, run.z_dim}, run.rng), y);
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
// term and the caller's terms when on.
void generator_step(GanRun& run, EpochSums& sums) {
  const GanSettings& s = run.settings;
  TensorF gy;
  std::vector<int64_t> label_rows;
  if (run.c > 0) {
    for (int64_t i = 0; i < run.batch; ++i) {
      label_rows.push_back(static_cast<int64_t>(uniform_index(run.rng, run.data.size())));
    }
    gy = rows_of(run.data.y, label_rows);
  }
  const TensorF generated = run.g.forward(normal_tensor({run.batch, run.z_dim}, run.rng), gy);
  const TensorF score = run.d.forward(generated, gy);
  TensorF g_loss = s.dcgan ? bce_with_logits(score, TensorF::ones(score.shape())) : neg(mean(score));
  if (s.auxiliary) {
    const std::vector<int64_t> asked = cells_of(run.data, label_rows);
    const TensorF logits = run.aux->forward(generated, TensorF());
    g_loss = add(g_loss, mul_scalar(cross_entropy(logits, asked), s.w_aux));
    sums.aux_fake += accuracy_against(logits, asked);
  }
  for (std::size_t i = 0; i < run.terms.size(); ++i) {
    if (!(run.terms[i].weight > 0)) continue;
    const TensorF value = run.terms[i].loss(generated, gy);
    g_loss = add(g_loss, mul_scalar(value, s.w_terms[i]));
    sums.terms[i] += static_cast<double>(value.item());
  }
  run.g_opt.zero_grad();
  backward_into(g_loss, run.g.parameters());  // the critic's (and auxiliary's) weight gradients would go unused
  run.g_opt.step();
  ++sums.generator_steps;
  sums.g += static_cast<double>(g_loss.item());
}

// The epoch's means as train_gan reports them.
TrainingProgress epoch_progress(int epoch, const GanRun& run, int epochs, const EpochSums& sums,
                                const GanTrainingResult& result, double elapsed_s, double epoch_start_s) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  TrainingProgress p;
  p.epoch = epoch;
  p.epochs = epochs;
  p.step = result.generator_steps;
  p.elapsed_s = elapsed_s;
  p.eta_s = estimate_remaining_s(p.elapsed_s, epoch, epochs);
  const auto k = static_cast<double>(sums.critic_steps);
  const auto g = static_cast<double>(sums.generator_steps);
  p.metrics["critic_loss"] = sums.loss / k;
  p.metrics["wasserstein"] = sums.w / k;
  p.metrics["gradient_penalty"] = sums.gp / k;
  p.metrics["mismatch_gap"] = sums.mismatch / k;
  p.metrics["aux_loss_real"] = sums.aux_real / k;
  p.metrics["aux_accuracy_fake"] = !run.settings.auxiliary ? 0.0 : g > 0 ? sums.aux_fake / g : kNaN;
  for (std::size_t i = 0; i < run.terms.size(); ++i) p.metrics[run.terms[i].metric] = g > 0 ? sums.terms[i] / g : kNaN;
  p.metrics["generator_loss"] = g > 0 ? sums.g / g : kNaN;
  p.metrics["critic_steps"] = static_cast<double>(result.critic_steps);
  p.metrics["seconds_per_critic_step"] = (p.elapsed_s - epoch_start_s) / k;
  return p;
}

// The auxiliary classifier: the critic's shape, no condition input, one logit per cell.
void make_auxiliary(const Critic<float>& critic, const GanTrainerOptions& options, const AdamOptions& adam,
                    std::optional<Critic<float>>& aux, std::optional<Adam<float>>& aux_opt) {
  CriticConfig config = critic.config();
  config.cond_dim = 0;
  config.batch_norm = false;
  config.outputs = options.cells;
  Rng aux_init(options.seed ^ 0x61757863u);  // "auxc": its own stream, the GAN's draws are unchanged
  aux.emplace(config, aux_init);
  aux->set_training(true);
  aux_opt.emplace(aux->parameters(), adam);
}

// What the run needs to continue from here (gan_resume_state.h).
GanResumeState capture_resume_state(const GanRun& run, int64_t since_generator, const std::vector<int64_t>& order) {
  GanResumeState state;
  state.generator = capture_adam_state(run.g_opt, run.g);
  state.critic = capture_adam_state(run.d_opt, run.d);
  if (run.aux) {
    for (const auto& [name, t] : run.aux->state()) state.auxiliary_weights.emplace_back(name, t.clone());
    state.auxiliary = capture_adam_state(*run.aux_opt, *run.aux);
  }
  state.draws = run.rng;
  state.critic_steps_since_generator = since_generator;
  state.order = order;
  return state;
}

// Continues the optimizers, the auxiliary classifier and the draws from
// `state`, each where it holds one (an older checkpoint has only the
// optimizers: the rest starts afresh).
void restore_resume_state(const GanResumeState& state, GanRun& run) {
  if (state.empty()) return;
  restore_adam_state(state.generator, run.g, run.g_opt);
  restore_adam_state(state.critic, run.d, run.d_opt);
  if (run.aux && state.has_auxiliary()) {
    Checkpoint weights;
    for (const auto& [name, t] : state.auxiliary_weights) weights.tensors.emplace_back(name, t);
    assign_named_tensors(weights, run.aux->state());
    restore_adam_state(state.auxiliary, *run.aux, *run.aux_opt);
  }
  if (state.draws) run.rng = *state.draws;
}

// The loop's sample order and its critic steps since the last generator step
// from `state`, when it holds them (`order` is the identity before).
void continue_loop_from(const GanResumeState& state, std::vector<int64_t>& order, int64_t& since_generator) {
  if (!state.draws) return;
  std::vector<int64_t> sorted = state.order;
  std::sort(sorted.begin(), sorted.end());
  if (sorted != order) {
    throw std::invalid_argument("train_gan: the resume state's sample order is not a permutation of the " +
                                std::to_string(order.size()) + " training samples");
  }
  order = state.order;
  since_generator = state.critic_steps_since_generator;
}

// The epochs of a run, reporting after each.
void run_epochs(GanRun& run, const GanTrainerOptions& options, const TrainingCallback& progress, std::stop_token stop,
                const GanEpochCallback& on_epoch, GanTrainingResult& result) {
  const int64_t n = run.data.size();
  const int64_t batches_per_epoch = std::max<int64_t>(1, n / run.batch);
  std::vector<int64_t> order(static_cast<std::size_t>(n));
  for (int64_t i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  int64_t since_generator = 0;
  continue_loop_from(options.resume_from, order, since_generator);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&start] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  for (int epoch = 1; epoch <= options.epochs && !result.stopped; ++epoch) {
    portable_shuffle(order, run.rng);
    EpochSums sums;
    sums.terms.assign(run.terms.size(), 0.0);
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
    const TrainingProgress p = epoch_progress(epoch, run, options.epochs, sums, result, elapsed(), epoch_start);
    result.history.push_back(p);
    if (progress) progress(p);
    if (on_epoch) {
      run.g.set_training(false);
      run.d.set_training(false);
      on_epoch(p, capture_resume_state(run, since_generator, order));
      run.g.set_training(true);
      run.d.set_training(true);
    }
  }
  result.seconds = elapsed();
}

}  // namespace

GanTrainingResult train_gan(Generator<float>& generator, Critic<float>& critic, const GanTrainingSet& data,
                            const GanTrainerOptions& options, const std::vector<GeneratorLossTerm>& terms,
                            const TrainingCallback& progress, std::stop_token stop, const GanEpochCallback& on_epoch) {
  check_gan_training(generator, critic, data, options, terms);
  const GanSettings settings = settings_of(options, terms);
  keep_freed_memory_in_the_heap();
  EvalModeOnExit eval_on_exit{generator, critic};
  generator.set_training(true);
  critic.set_training(true);
  const AdamOptions adam{options.learning_rate, options.beta1, options.beta2, 1e-8};
  Adam<float> g_opt(generator.parameters(), adam);
  Adam<float> d_opt(critic.parameters(), adam);
  Rng rng(options.seed);
  std::optional<Critic<float>> aux;
  std::optional<Adam<float>> aux_opt;
  if (settings.auxiliary) make_auxiliary(critic, options, adam, aux, aux_opt);
  GanRun run{data,
             settings,
             terms,
             generator,
             critic,
             g_opt,
             d_opt,
             aux,
             aux_opt,
             rng,
             std::min(options.batch_size, data.size()),
             generator.config().z_dim,
             generator.config().cond_dim};
  restore_resume_state(options.resume_from, run);
  GanTrainingResult result;
  run_epochs(run, options, progress, stop, on_epoch, result);
  return result;
}

}  // namespace motion
