// motion-lab train generator / eval generator / eval recognizer / publish generator (study chapter 6).
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "core/generate/gan_hyperparameters.h"
#include "core/generate/generator_metrics.h"
#include "core/generate/generator_run.h"
#include "core/generate/held_out_scene_grid.h"
#include "core/generate/recognizer_cross_validation.h"
#include "core/generate/wgan_trainer.h"
#include "core/io/comma_list.h"
#include "core/io/model_repository.h"
#include "core/parallel/thread_pool.h"
#include "tools/motion_lab/commands.h"
#include "tools/motion_lab/corpus_source.h"
#include "tools/motion_lab/generator_claims.h"
#include "tools/motion_lab/interrupt.h"
#include "tools/motion_lab/json_number.h"
#include "tools/motion_lab/progress_bar.h"
#include "tools/motion_lab/publish_target.h"
#include "tools/motion_lab/run_log.h"

namespace motion::lab {
namespace {

using json = nlohmann::ordered_json;

constexpr auto number = json_number<json>;

SynthesisCorpus prepare(const std::vector<Trial>& trials) {
  ProgressBar bar("preprocess");
  SynthesisCorpus corpus =
      prepare_synthesis_corpus(trials, [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
  bar.finish(std::to_string(corpus.trials.size()) + " usable, " + std::to_string(corpus.rejected.size()) + " rejected");
  return corpus;
}

// A named simulated corpus (default, validation-2, sealed) or a seed.
uint64_t parse_corpus_name_or_seed(const std::string& text, const std::string& option) {
  if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos && text.size() <= 19) {
    return std::stoull(text);
  }
  try {
    return sim::named_corpus_seed(text);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(option, std::string(e.what()) + " or a seed");
  }
}

bool is_checkpoint_file(const std::string& path) { return path.size() > 5 && path.substr(path.size() - 5) == ".ckpt"; }

json set_json(const MotionSetMetrics& m) {
  json o;
  o["n"] = m.n;
  o["fid_train"] = number(m.fid_train);
  o["fid_test"] = number(m.fid_test);
  o["accuracy"] = number(m.accuracy);
  for (const auto& [field, a] : m.field_accuracy) o["accuracy_" + field] = number(a);
  o["diversity"] = number(m.diversity);
  o["multimodality"] = number(m.multimodality);
  o["impossible_rate"] = number(m.plausibility.impossible_rate);
  o["head_rigid_std_m"] = number(m.plausibility.head_rigid_std_m);
  o["shoulder_rigid_std_m"] = number(m.plausibility.shoulder_rigid_std_m);
  o["waist_rigid_std_m"] = number(m.plausibility.waist_rigid_std_m);
  o["bowl_hand_distance_m"] = number(m.plausibility.bowl_hand_distance_m);
  o["foot_sliding_mps"] = number(m.plausibility.foot_sliding_mps);
  const StrictPlausibility& s = m.strict;
  o["strict"] = {{"impossible_rate", number(s.impossible_rate)},
                 {"bowl_through_body", number(s.bowl_through_body)},
                 {"hand_through_torso", number(s.hand_through_torso)},
                 {"foot_through_floor", number(s.foot_through_floor)},
                 {"overreach", number(s.overreach)},
                 {"planted_toe_height_m", number(s.planted_toe_height_m)}};
  return o;
}

json memorisation_json(const MemorisationStats& m) {
  return {{"generated_nn_median", number(m.generated_median)},
          {"real_unseen_nn_median", number(m.real_median)},
          {"generated_nn_mean", number(m.generated_mean)},
          {"real_unseen_nn_mean", number(m.real_mean)},
          {"generated_below_real_p5", number(m.generated_below_real_p5)}};
}

json weight_effects_json(const WeightEffects& w) {
  json tempo, flexion;
  for (const auto& [label, v] : w.tempo_mps) tempo[label] = number(v);
  for (const auto& [label, v] : w.flexion_deg) flexion[label] = number(v);
  return {{"tempo_mps", tempo},
          {"flexion_deg", flexion},
          {"tempo_effect_mps", number(w.tempo_effect_mps)},
          {"flexion_effect_deg", number(w.flexion_effect_deg)},
          {"tempo_effect_se_mps", number(w.tempo_effect_se_mps)},
          {"flexion_effect_se_deg", number(w.flexion_effect_se_deg)}};
}

json stepping_json(const Stepping& s) {
  return {{"motions", s.motions}, {"toe_over_pelvis", number(s.toe_over_pelvis)}, {"leg_p99_m", number(s.leg_p99_m)}};
}

json scene_json(const SceneErrorStats& s) {
  return {{"n", s.n},
          {"end_error_median_m", number(s.end_error_median_m)},
          {"end_error_p95_m", number(s.end_error_p95_m)},
          {"end_error_mean_m", number(s.end_error_mean_m)},
          {"start_height_error_median_m", number(s.start_height_error_median_m)},
          {"end_height_error_median_m", number(s.end_height_error_median_m)},
          {"requested_distance_median_m", number(s.requested_distance_median_m)}};
}

// Population standard deviation of one number over the recognizer runs.
double spread_of(const std::vector<RecognizerRun>& runs, double RecognizerRun::*field) {
  double sum = 0, sum_sq = 0;
  for (const RecognizerRun& r : runs) {
    sum += r.*field;
    sum_sq += (r.*field) * (r.*field);
  }
  const auto n = static_cast<double>(runs.size());
  return std::sqrt(std::max(0.0, sum_sq / n - (sum / n) * (sum / n)));
}

json recognizers_json(const GeneratorEvaluation& r) {
  json runs = json::array();
  for (const RecognizerRun& run : r.recognizers) {
    json o;
    o["seed"] = run.seed;
    o["train_accuracy"] = number(run.train_accuracy);
    o["validation_accuracy"] = number(run.validation_accuracy);
    o["best_epoch"] = run.best_epoch;
    o["fid_test"] = number(run.generated_fid_test);
    o["accuracy"] = number(run.generated_accuracy);
    for (const auto& [field, a] : run.generated_field_accuracy) o["accuracy_" + field] = number(a);
    o["real_accuracy"] = number(run.real_accuracy);
    for (const auto& [field, a] : run.real_field_accuracy) o["real_accuracy_" + field] = number(a);
    o["real_train_accuracy"] = number(run.real_train_accuracy);
    for (const auto& [field, a] : run.real_train_field_accuracy) o["real_train_accuracy_" + field] = number(a);
    o["fid_matched"] = number(run.fid_matched);
    o["fid_matched_floor"] = number(run.fid_matched_floor);
    runs.push_back(o);
  }
  json spread;
  spread["fid_test"] = number(spread_of(r.recognizers, &RecognizerRun::generated_fid_test));
  spread["accuracy"] = number(spread_of(r.recognizers, &RecognizerRun::generated_accuracy));
  spread["real_accuracy"] = number(spread_of(r.recognizers, &RecognizerRun::real_accuracy));
  spread["fid_matched"] = number(spread_of(r.recognizers, &RecognizerRun::fid_matched));
  spread["fid_matched_floor"] = number(spread_of(r.recognizers, &RecognizerRun::fid_matched_floor));
  return {{"runs", runs}, {"sd", spread}};
}

// Provenance keys of the numbers `publish generator` measured (ListModels
// shows them as metrics).
constexpr const char* kEvaluationProvenancePrefix = "eval_";

std::string format_truncation(double t) {
  std::ostringstream out;
  out << t;
  return t == 0 ? "0 (none)" : out.str();
}

// The names of --recognizer-choose-by.
const std::map<std::string, EpochChoice>& epoch_choices() {
  static const std::map<std::string, EpochChoice> choices{{"accuracy", EpochChoice::kAccuracy},
                                                          {"loss", EpochChoice::kLoss}};
  return choices;
}

std::string epoch_choice_name(EpochChoice choice) {
  for (const auto& [name, c] : epoch_choices()) {
    if (c == choice) return name;
  }
  return "";
}

// The training settings of the evaluation's recognizer (motion_recognizer.h).
void add_recognizer_options(CLI::App& cmd, RecognizerOptions& r) {
  cmd.add_option("--recognizer-epochs", r.epochs, "training epochs of the recognizer (at most)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd.add_option("--recognizer-augment", r.augment_copies, "augmentation copies for the recognizer")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd.add_option("--recognizer-patience", r.patience, "epochs without a better validation figure before it stops")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd.add_option("--recognizer-lr", r.learning_rate, "the recognizer's Adam learning rate")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  cmd.add_option("--recognizer-validation-participants", r.validation_participants,
                 "training participants kept out of the recognizer's training for its early stopping")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd.add_option("--recognizer-choose-by", r.choose_by,
                 "the validation figure that picks the recognizer's epoch: accuracy (ties: lower loss; the "
                 "default) | loss")
      ->transform(CLI::CheckedTransformer(epoch_choices(), CLI::ignore_case));
}

void add_evaluation_options(CLI::App& cmd, GeneratorEvaluationOptions& e) {
  cmd.add_option("--count", e.count, "generated motions")->check(CLI::Range(2, 1000000))->capture_default_str();
  cmd.add_option("--seed", e.seed, "seed of generation and pair sampling")->capture_default_str();
  add_recognizer_options(cmd, e.recognizer);
  cmd.add_option("--recognizer-seeds", e.recognizer_seeds, "recognizers trained (their figures are averaged)")
      ->check(CLI::Range(1, 20))
      ->capture_default_str();
  cmd.add_option("--recognizer-fields", e.recognizer_fields,
                 "condition fields the recognizer tells apart, e.g. weight,balance for a model conditioned on the "
                 "size too (default: the model's)")
      ->delimiter(',');
}

// `source`'s corpus, split as `model` was trained (its held-out participants).
// With an unseen corpus (another simulator seed: new participants), its
// trials replace the held-out ones as the real comparison set, and the
// model's held-out participants take no part.
struct ModelCorpus {
  SynthesisCorpus corpus, unseen;
  SynthesisSplit split;       // points into corpus (and unseen): keep the ModelCorpus alive while it is used
  std::string unseen_source;  // empty: the held-out participants are the comparison
};
std::unique_ptr<ModelCorpus> corpus_of(const GeneratorModel& model, const CorpusSource& source,
                                       const std::optional<CorpusSource>& unseen = std::nullopt) {
  auto c = std::make_unique<ModelCorpus>();
  c->corpus = prepare(source.load());
  const auto held = model.provenance.find("held_out_participants");
  c->split =
      split_synthesis_corpus(c->corpus, held == model.provenance.end() ? std::vector<std::string>{}
                                                                       : split_commas(held->second, EmptyItems::kSkip));
  if (model.provenance.count("held_out_scene_grid")) c->split.train = without_held_out_scenes(c->split.train);
  if (unseen) {
    c->unseen = prepare(unseen->load());
    c->unseen_source = unseen->describe();
    c->split.test.clear();
    for (const SynthesisTrial& t : c->unseen.trials) c->split.test.push_back(&t);
  }
  return c;
}

// The generator evaluation on that split, as one JSON object.
json evaluation_json(const GeneratorModel& model, const std::string& path, const CorpusSource& source,
                     const ModelCorpus& data, const GeneratorEvaluationOptions& e) {
  const SynthesisCorpus& corpus = data.corpus;
  const SynthesisSplit& split = data.split;
  ProgressBar bar("train recognizer");
  const GeneratorEvaluation r = evaluate_generator(model, split, e, [&bar](const TrainingProgress& p) {
    bar.update(static_cast<std::size_t>(p.epoch), static_cast<std::size_t>(p.epochs));
  });
  bar.finish("recognizer training accuracy " + std::to_string(r.recognizer_train_accuracy));
  json out = set_json(r.generated);
  out["real"] = set_json(r.real);
  out["fid_matched"] = number(r.fid_matched);
  out["fid_matched_floor"] = number(r.fid_matched_floor);
  out["matched_n"] = r.matched_n;
  out["memorisation"] = memorisation_json(r.memorisation);
  if (r.memorisation_augmented.generated > 0)
    out["memorisation_augmented"] = memorisation_json(r.memorisation_augmented);
  out["kinematic"] = {{"fid_train", number(r.kinematic.fid_train)},
                      {"fid_matched", number(r.kinematic.fid_matched)},
                      {"fid_matched_floor", number(r.kinematic.fid_matched_floor)}};
  for (std::size_t i = 0; i < r.kinematic.mean_gap_sd.size(); ++i) {
    out["kinematic"]["mean_gap_sd"][kinematic_feature_names()[i]] = number(r.kinematic.mean_gap_sd[i]);
  }
  out["stepping"] = {{"generated", stepping_json(r.stepping_generated)},
                     {"real_train", stepping_json(r.stepping_real_train)},
                     {"held_out", stepping_json(r.stepping_held_out)}};
  if (!r.weight_generated.tempo_mps.empty()) {
    out["weight_effects"] = {{"generated", weight_effects_json(r.weight_generated)},
                             {"real_train", weight_effects_json(r.weight_real_train)}};
  }
  out["recognizers"] = recognizers_json(r);
  out["real_train"] = {{"n", r.train_trials},
                       {"diversity", number(r.real_train_diversity)},
                       {"multimodality", number(r.real_train_multimodality)},
                       {"accuracy", number(r.real_train_accuracy)}};
  for (const auto& [field, a] : r.real_train_field_accuracy) out["real_train"]["accuracy_" + field] = number(a);
  out["model"] = path;
  out["variant"] = to_string(model.variant());
  out["truncation"] = e.truncation.value_or(model.default_truncation);
  out["condition"] = model.schema().describe();
  out["data"] = source.describe();
  out["held_out"] = split.held_out;
  if (!data.unseen_source.empty()) out["unseen"] = data.unseen_source + " (all its participants)";
  out["train_trials"] = r.train_trials;
  out["test_trials"] = r.test_trials;
  out["recognizer_classes"] = r.recognizer_classes;
  out["recognizer_train_accuracy"] = number(r.recognizer_train_accuracy);
  out["rejected_trials"] = corpus.rejected.size();
  const DurationMetrics& d = r.durations;
  json durations;
  durations["model"] = d.motion_term ? "cell log-normal + motion term" : "cell log-normal";
  durations["heldout_rmse_log"] = number(d.rmse_log);
  durations["heldout_rmse_log_cell_only"] = number(d.rmse_log_cell_only);
  durations["generated_mean_s"] = number(d.generated_mean_s);
  durations["generated_std_log"] = number(d.generated_std_log);
  durations["real_mean_s"] = number(d.real_mean_s);
  durations["real_std_log"] = number(d.real_std_log);
  const DurationRegression& term = model.durations.motion_term();
  if (term.active()) {
    durations["cv_rmse_log"] = term.cv_rmse_log;
    durations["cv_rmse_log_cell_only"] = term.cv_rmse_log_cell_only;
    durations["lambda"] = term.lambda;
  }
  if (model.durations.distance_term().fitted) durations["distance_slope"] = model.durations.distance_term().slope;
  out["durations"] = durations;
  if (r.scene_train.n > 0) {
    out["scene"] = {{"train", scene_json(r.scene_train)},
                    {"held_out", scene_json(r.scene_held_out)},
                    {"grid", scene_json(r.scene_grid)}};
    if (r.scene_held_out_network.n > 0) out["scene"]["held_out_network"] = scene_json(r.scene_held_out_network);
  }
  return out;
}

struct TrainOptions {
  CorpusSource source;
  std::array<double, kGanHyperparameters.size()> hyperparameters = gan_defaults();  // gan_hyperparameters.h's order
  std::string scale_centre = "trunk";
  std::string variant = "wgan-gp";
  bool unconditional = false;
  bool scene_inputs = false;
  std::string condition = "weight,balance";
  uint64_t seed = 1;
  int threads = 0;
  std::string output = "markers";
  std::optional<double> truncation;  // unset: the resumed model's, else 0
  std::string resume;
  bool fresh_auxiliary_and_draws = false;
  std::string out;
  PublishTarget target;  // --force, --publish-interrupted (target.out = out)
};

GeneratorRunOptions run_options(const TrainOptions& o) {
  GeneratorRunOptions r;
  r.variant = parse_gan_variant(o.variant);
  r.condition = o.unconditional ? std::vector<std::string>{} : split_commas(o.condition, EmptyItems::kSkip);
  r.output = parse_generator_output(o.output);
  r.scale_about_floor = parse_scale_centre(o.scale_centre);
  r.scene_inputs = o.scene_inputs;
  r.seed = o.seed;
  r.truncation = o.truncation;
  for (std::size_t i = 0; i < kGanHyperparameters.size(); ++i) {
    set_gan_hyperparameter(r, kGanHyperparameters[i], o.hyperparameters[i]);
  }
  return r;
}

json run_summary(const GeneratorRunSetup& s, const std::string& variant, const GanTrainingResult& r) {
  const double per_step = r.critic_steps > 0 ? r.seconds / static_cast<double>(r.critic_steps) : 0.0;
  json summary;
  summary["variant"] = variant;
  summary["condition"] = s.model.schema().describe();
  summary["train_trials"] = s.split.train.size();
  summary["train_samples"] = s.data.size();
  summary["held_out"] = s.split.held_out;
  summary["epochs_run"] = r.epochs_run;
  summary["critic_steps"] = r.critic_steps;
  summary["generator_steps"] = r.generator_steps;
  summary["seconds"] = r.seconds;
  summary["seconds_per_critic_step"] = per_step;
  summary["seconds_per_epoch"] = r.epochs_run > 0 ? r.seconds / r.epochs_run : 0.0;
  if (!r.history.empty()) {
    json last;
    for (const auto& [k, v] : r.history.back().metrics) last[k] = number(v);
    summary["last_epoch"] = last;
  }
  return summary;
}

// motion-lab train generator: the run of generator_run.h with a progress bar,
// a per-epoch training checkpoint that a resumed run continues from exactly,
// and the publish.
void run_train_generator(TrainOptions& o, const CLI::App& cmd) {
  if (o.threads > 0) set_num_threads(o.threads);
  if (o.truncation) check_truncation(*o.truncation, "--truncation");
  o.target.out = o.out;
  const SynthesisCorpus corpus = prepare(o.source.load());
  std::optional<GeneratorResume> resume;
  if (!o.resume.empty()) resume = load_generator_resume(resolve_model_path(o.resume));
  if (resume && o.fresh_auxiliary_and_draws) resume->drop_auxiliary_and_draws();
  GeneratorRunSetup s = set_up_generator_run(corpus, run_options(o), o.source.describe(), resume ? &*resume : nullptr);
  GeneratorModel& model = s.model;

  std::ostringstream log;
  log << run_log_header("train generator", cmd);
  log << "\n# corpus: " << o.source.describe() << ", " << corpus.trials.size() << " usable trials, "
      << corpus.rejected.size() << " rejected; " << s.split.train.size() << " train (" << s.data.size() << " samples), "
      << s.split.test.size() << " held out (" << join_list(s.split.held_out) << ")\n";
  log << generator_training_log_header();

  // The per-epoch checkpoint: the .ckpt itself, or <folder>/training.ckpt.
  const std::string epoch_path = is_checkpoint_file(o.out) ? o.out : o.out + "/training.ckpt";
  if (!is_checkpoint_file(o.out)) std::filesystem::create_directories(o.out);
  ProgressBar bar("train generator");
  const StopOnInterrupt interrupt;  // Ctrl-C: stop at the next step; published only with --publish-interrupted
  const GanTrainingResult r = train_gan(
      model, s.data, s.training,
      [&bar](const TrainingProgress& e) {
        char extra[240];
        std::snprintf(extra, sizeof extra, "D %.4f  W %.4f  GP %.4f  G %.4f  M %.4f  A %.3f  F %.3f",
                      e.metrics.at("critic_loss"), e.metrics.at("wasserstein"), e.metrics.at("gradient_penalty"),
                      e.metrics.at("generator_loss"), e.metrics.at("mismatch_gap"), e.metrics.at("aux_accuracy_fake"),
                      e.metrics.at("foot_contact_loss"));
        bar.update(static_cast<std::size_t>(e.epoch), static_cast<std::size_t>(e.epochs), extra);
      },
      interrupt.token(),
      [&](const TrainingProgress& e, const GanResumeState& state) {
        model.provenance["epochs_run"] = std::to_string(e.epoch);
        Checkpoint checkpoint = model.to_checkpoint();
        state.append_to(checkpoint);
        save_checkpoint(epoch_path, checkpoint);
      });
  bar.finish(std::to_string(r.epochs_run) + " epochs, " + std::to_string(r.critic_steps) + " critic steps");
  for (const auto& e : r.history) log << generator_training_log_row(e);
  finish_generator_run(model, r, s.training.epochs, interrupt.interrupted());
  if (interrupt.interrupted()) log << "# interrupted: " << model.provenance["stopped"] << "\n";
  json summary = run_summary(s, o.variant, r);
  log << "# summary: " << summary.dump() << "\n";
  const json written = o.target.write(model.to_checkpoint(), {{"training.log", log.str()}},
                                      o.target.generator_decision(), interrupt.interrupted());
  for (const auto& [k, v] : written.items()) summary[k] = v;
  std::cout << summary.dump() << "\n";
}

// The numeric hyperparameters of motion-lab train generator, one option
// each, from gan_hyperparameters.h (flag, default, range, help).
void add_generator_hyperparameter_options(CLI::App* cmd, TrainOptions* o) {
  for (std::size_t i = 0; i < kGanHyperparameters.size(); ++i) {
    const GanHyperparameter& h = kGanHyperparameters[i];
    const auto check = [&h](std::string& text) { return gan_hyperparameter_text_problem(h, text); };
    cmd->add_option("--" + std::string(h.flag), o->hyperparameters[i], std::string(h.help))
        ->check(CLI::Validator(check, gan_range_text(h)))
        ->capture_default_str();
  }
}

// The data and model options of motion-lab train generator.
void add_generator_schedule_options(CLI::App* cmd, TrainOptions* o) {
  add_generator_hyperparameter_options(cmd, o);
  cmd->add_option("--scale-centre", o->scale_centre,
                  "augmentation scales about the trunk centre (trunk, the study's) or its point on the floor "
                  "(floor: feet stay on the floor)")
      ->check(CLI::IsMember({"trunk", "floor"}))
      ->capture_default_str();
  cmd->add_option("--variant", o->variant, "wgan-gp | wgan-gp-bn (batch norm in the generator) | dcgan")
      ->check(CLI::IsMember({"wgan-gp", "wgan-gp-bn", "dcgan"}))
      ->capture_default_str();
  cmd->add_flag("--unconditional", o->unconditional, "no condition vector");
  cmd->add_flag("--scene-inputs", o->scene_inputs,
                "also condition on the scene: the bowl's end relative to its start in the person's start frame and "
                "both table heights (scene_condition.h; train on a corpus with --scenes varied)");
  cmd->add_option("--condition", o->condition, "condition fields in order, e.g. weight,balance,size")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the split, augmentation, initialisation and training")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")->check(CLI::Range(0, 256));
}

// The output-layer option of motion-lab train generator.
void add_generator_output_option(CLI::App* cmd, TrainOptions* o) {
  cmd->add_option(
         "--output", o->output,
         "generator output layer: markers (the reference network) | rigid-markers (head, thorax and "
         "pelvis rigid by construction) | rigid-grounded (and the toes kept above the floor) | rigid-reach "
         "(and the hands kept within reach of the shoulders) | rigid-legs (and the toes within the legs' reach of the "
         "hips)")
      ->check(CLI::IsMember(generator_output_names()))
      ->capture_default_str();
}

// motion-lab eval generator: the evaluation of `model_path` against the
// model's held-out participants or every participant of `unseen`.
void run_eval_generator(const CorpusSource& source, const std::string& model_path, const GeneratorEvaluationOptions& e,
                        bool as_json, int threads, const std::string& unseen, const std::string& strategy) {
  if (threads > 0) set_num_threads(threads);
  const std::string path = resolve_model_path(model_path);
  const GeneratorModel model = GeneratorModel::load(path);
  check_truncation(e.truncation.value_or(model.default_truncation), "--truncation");
  std::optional<CorpusSource> unseen_source;
  if (!unseen.empty()) {
    unseen_source.emplace(source);
    unseen_source->data_dir.clear();
    unseen_source->simulation.seed = parse_corpus_name_or_seed(unseen, "--unseen-corpus");
  }
  const std::unique_ptr<ModelCorpus> data = corpus_of(model, source, unseen_source);
  json out = evaluation_json(model, path, source, *data, e);
  if (!strategy.empty()) out["conditional_claims"] = conditional_claims_json(model, data->split, strategy, e);
  std::cout << (as_json ? out.dump() : out.dump(2)) << "\n";
}

json recognizer_options_json(const RecognizerOptions& r) {
  return {{"epochs", r.epochs},
          {"augment_copies", r.augment_copies},
          {"patience", r.patience},
          {"learning_rate", r.learning_rate},
          {"validation_participants", r.validation_participants},
          {"choose_by", epoch_choice_name(r.choose_by)},
          {"seed", r.seed}};
}

json cross_validation_json(const RecognizerCrossValidation& cv) {
  json folds = json::array();
  for (const RecognizerFold& f : cv.folds) {
    json o{{"participants", f.participants},
           {"trials", f.trials},
           {"best_epoch", f.best_epoch},
           {"train_accuracy", number(f.train_accuracy)},
           {"validation_accuracy", number(f.validation_accuracy)},
           {"accuracy", number(f.accuracy)}};
    for (const auto& [field, a] : f.field_accuracy) o["accuracy_" + field] = number(a);
    folds.push_back(o);
  }
  json out{{"accuracy", number(cv.accuracy_mean)}, {"accuracy_sd", number(cv.accuracy_sd)}};
  for (const auto& [field, a] : cv.field_accuracy) out["accuracy_" + field] = number(a);
  out["best_epoch_mean"] = number(cv.best_epoch_mean);
  out["folds"] = folds;
  return out;
}

// motion-lab eval recognizer: the evaluation recognizer's accuracy on
// participants it did not train on, by folds over `model`'s training
// participants only (its held-out participants take no part).
void run_eval_recognizer(const CorpusSource& source, const std::string& model_path, const RecognizerOptions& r,
                         int folds, bool as_json, int threads) {
  if (threads > 0) set_num_threads(threads);
  const std::string path = resolve_model_path(model_path);
  const GeneratorModel model = GeneratorModel::load(path);
  const std::unique_ptr<ModelCorpus> data = corpus_of(model, source);
  const ConditionSchema schema = recognizer_schema(model);
  ProgressBar bar("train recognizers");
  RecognizerCrossValidation cv;
  try {
    cv = cross_validate_recognizer(data->split.train, schema, r, folds, [&bar](const TrainingProgress& p) {
      bar.update(static_cast<std::size_t>(p.epoch), static_cast<std::size_t>(p.epochs));
    });
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--folds", e.what());
  }
  bar.finish("accuracy " + std::to_string(cv.accuracy_mean));
  json out{{"model", path},
           {"data", source.describe()},
           {"training_participants_only", true},
           {"held_out_participants", data->split.held_out},
           {"folds", folds},
           {"recognizer", recognizer_options_json(r)}};
  out.update(cross_validation_json(cv));
  std::cout << (as_json ? out.dump() : out.dump(2)) << "\n";
}

// motion-lab eval scene: does a generator with scene inputs put the bowl where
// it is asked, for the scenes of its held-out participants (scene_accuracy.h)?
void run_eval_scene(const CorpusSource& source, const std::string& model_path, uint64_t seed, bool as_json,
                    int threads) {
  if (threads > 0) set_num_threads(threads);
  const std::string path = resolve_model_path(model_path);
  const GeneratorModel model = GeneratorModel::load(path);
  const std::unique_ptr<ModelCorpus> data = corpus_of(model, source);
  if (data->split.test.empty()) throw CLI::ValidationError("--model", "the model has no held-out participants");
  json out{{"model", path},
           {"data", source.describe()},
           {"held_out_participants", data->split.held_out},
           {"seed", seed},
           {"condition", model.schema().describe()}};
  try {
    out["held_out"] = scene_json(scene_errors(model, data->split.test, seed));
    out["grid"] = scene_json(scene_grid_errors(model, seed, kGridMotionsPerCell));
    if (model.bowl_end_warp) {
      GeneratorModel network = model;
      network.bowl_end_warp = false;
      out["held_out_network"] = scene_json(scene_errors(network, data->split.test, seed));
      out["grid_network"] = scene_json(scene_grid_errors(network, seed, kGridMotionsPerCell));
    }
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--model", e.what());
  }
  std::cout << (as_json ? out.dump() : out.dump(2)) << "\n";
}

void add_eval_scene_command(CLI::App& eval) {
  auto source = std::make_shared<CorpusSource>();
  auto model_path = std::make_shared<std::string>();
  auto seed = std::make_shared<uint64_t>(1);
  auto as_json = std::make_shared<bool>(false);
  auto threads = std::make_shared<int>(0);
  CLI::App* cmd = eval.add_subcommand(
      "scene",
      "the bowl's end and table heights of generated motions against the scenes they were asked for: one motion per "
      "trial of the model's held-out participants (a generator with scene inputs; train it on --scenes varied)");
  source->add_options(*cmd);
  cmd->add_option("--model", *model_path, "a generator checkpoint or model folder (its split and schema)")->required();
  cmd->add_option("--seed", *seed, "seed of the generated motions")->capture_default_str();
  cmd->add_option("--threads", *threads, "worker threads (0: all cores)")->check(CLI::Range(0, 256));
  cmd->add_flag("--json", *as_json, "print one JSON object on one line");
  cmd->callback([source, model_path, seed, as_json, threads] {
    run_eval_scene(*source, *model_path, *seed, *as_json, *threads);
  });
}

void add_eval_recognizer_command(CLI::App& eval) {
  auto source = std::make_shared<CorpusSource>();
  auto model_path = std::make_shared<std::string>();
  auto r = std::make_shared<RecognizerOptions>();
  auto folds = std::make_shared<int>(5);
  auto as_json = std::make_shared<bool>(false);
  auto threads = std::make_shared<int>(0);
  CLI::App* cmd = eval.add_subcommand(
      "recognizer",
      "how well the generator evaluation's recognizer reads condition cells on people it did not train on: folds "
      "over the model's training participants (its held-out participants take no part), to choose the "
      "recognizer's settings");
  source->add_options(*cmd);
  cmd->add_option("--model", *model_path, "a generator checkpoint or model folder (its split and schema)")->required();
  add_recognizer_options(*cmd, *r);
  cmd->add_option("--recognizer-seed", r->seed, "seed of the folds, the recognizers and their training")
      ->capture_default_str();
  cmd->add_option("--folds", *folds, "folds of whole participants")->check(CLI::Range(2, 1000))->capture_default_str();
  cmd->add_option("--threads", *threads, "worker threads (0: all cores)")->check(CLI::Range(0, 256));
  cmd->add_flag("--json", *as_json, "print one JSON object on one line");
  cmd->callback([source, model_path, r, folds, as_json, threads] {
    run_eval_recognizer(*source, *model_path, *r, *folds, *as_json, *threads);
  });
}

}  // namespace

void add_generator_commands(CLI::App& train, CLI::App& eval) {
  // ---- motion-lab train generator
  auto o = std::make_shared<TrainOptions>();
  CLI::App* cmd = train.add_subcommand("generator", "train the (conditional) WGAN-GP motion generator");
  o->source.add_options(*cmd);
  add_generator_schedule_options(cmd, o.get());
  add_generator_output_option(cmd, o.get());
  cmd->add_option("--truncation", o->truncation,
                  "default latent truncation the published model serves with: 0 (none) or 0.1-10 (default: the "
                  "resumed model's, else 0)")
      ->check(CLI::Number);
  cmd->add_option("--resume", o->resume,
                  "continue from a training checkpoint (<out>/training.ckpt: the run goes on as if it had not stopped) "
                  "or a model folder/.ckpt (weights; Adam restarts)");
  cmd->add_flag("--fresh-auxiliary-and-draws", o->fresh_auxiliary_and_draws,
                "with --resume from a training checkpoint: keep the weights and both networks' Adam states, start "
                "the auxiliary classifier and the run's draws afresh")
      ->needs("--resume");
  cmd->add_option("--out", o->out,
                  "a model folder (publishes the next version N/model.ckpt; a candidate when the folder has "
                  "versions, unless --force) or a .ckpt file")
      ->required();
  o->target.add_options(*cmd, true);
  cmd->callback([o, cmd] { run_train_generator(*o, *cmd); });

  // ---- motion-lab eval generator
  auto source = std::make_shared<CorpusSource>();
  auto model_path = std::make_shared<std::string>();
  auto e = std::make_shared<GeneratorEvaluationOptions>();
  auto as_json = std::make_shared<bool>(false);
  auto threads = std::make_shared<int>(0);
  CLI::App* ev = eval.add_subcommand(
      "generator",
      "FID (vs training and held-out motions), recognition accuracy, diversity, multimodality and plausibility of "
      "generated motions, beside the same numbers for real held-out motions");
  source->add_options(*ev);
  ev->add_option("--model", *model_path,
                 "a checkpoint file or a model folder (the version motiond serves from it by default)")
      ->required();
  add_evaluation_options(*ev, *e);
  ev->add_option("--truncation", e->truncation,
                 "latent truncation of the generated motions: 0 (none) or 0.1-10; default: the model's own")
      ->check(CLI::Number);
  ev->add_option("--threads", *threads, "worker threads (0: all cores)")->check(CLI::Range(0, 256));
  auto unseen = std::make_shared<std::string>();
  ev->add_option("--unseen-corpus", *unseen,
                 "compare with every participant of this simulated corpus (a name: default, validation-2, sealed; or "
                 "a seed) in place of the model's held-out participants (sealed: scripts/release-eval.sh only)");
  auto strategy = std::make_shared<std::string>();
  ev->add_option("--strategy-model", *strategy,
                 "also measure the study's conditional claims (strategy mix per condition through this strategy "
                 "classifier, trunk flexion per weight): a classifier checkpoint or model folder");
  ev->add_flag("--json", *as_json, "print one JSON object on one line");
  ev->callback([source, model_path, e, as_json, threads, unseen, strategy] {
    run_eval_generator(*source, *model_path, *e, *as_json, *threads, *unseen, *strategy);
  });
  add_eval_recognizer_command(eval);
  add_eval_scene_command(eval);
}

namespace {

// ---- motion-lab publish generator
struct PublishOptions {
  CorpusSource source;
  std::string model;
  PublishTarget target;
  std::optional<double> truncation;  // unset: keep the model's
  bool refit_durations = false;
  bool bowl_end_warp = false;
  bool label_defaults = false;
  bool evaluate = true;
  GeneratorEvaluationOptions evaluation;
  int threads = 0;
};

// Refits `model`'s duration model on its training split; returns the change, for the provenance.
std::string refit_durations(GeneratorModel& model, const ModelCorpus& data) {
  model.durations = fit_duration_model(data.split.train, model.schema(), &model.normalization);
  const DurationRegression& term = model.durations.motion_term();
  std::ostringstream change;
  change << "durations refitted on " << data.split.train.size() << " training trials: motion term "
         << (term.active() ? "active" : "inactive") << " (cross-validated log-duration RMSE " << term.cv_rmse_log
         << " against " << term.cv_rmse_log_cell_only << " for the cell means alone, " << term.folds
         << " participant folds)";
  const DurationDistanceTerm& distance = model.durations.distance_term();
  if (distance.fitted) {
    change << "; distance term: log-duration slope " << distance.slope << " per log metre of carry (residual "
           << distance.residual_std_log << ")";
  }
  model.provenance["duration_model"] =
      term.active() ? "lognormal per condition cell plus a ridge motion term, fitted on the training trials"
                    : "lognormal per condition cell, fitted on the training trials";
  if (distance.fitted) model.provenance["duration_model"] += ", with a carry-distance term";
  return change.str();
}

// Evaluates the model to be published; its figures go into the provenance and evaluation.json.
void attach_evaluation(GeneratorModel& model, const std::string& path, PublishOptions& o, const ModelCorpus& data,
                       std::vector<std::pair<std::string, std::string>>& files, std::ostream& log) {
  o.evaluation.truncation = std::nullopt;  // the new default
  const json evaluation = evaluation_json(model, path, o.source, data, o.evaluation);
  for (const char* key : {"fid_train", "fid_test", "accuracy", "diversity", "multimodality", "impossible_rate"}) {
    if (!evaluation[key].is_null()) {
      model.provenance[std::string(kEvaluationProvenancePrefix) + key] = evaluation[key].dump();
    }
    if (!evaluation["real"][key].is_null()) {
      model.provenance[std::string(kEvaluationProvenancePrefix) + "real_" + key] = evaluation["real"][key].dump();
    }
  }
  model.provenance[std::string(kEvaluationProvenancePrefix) + "count"] = std::to_string(o.evaluation.count);
  model.provenance[std::string(kEvaluationProvenancePrefix) + "seed"] = std::to_string(o.evaluation.seed);
  files.emplace_back("evaluation.json", evaluation.dump(2) + "\n");
  log << "# evaluation: " << evaluation.dump() << "\n";
}

// The training log of the model a version is derived from, appended to `log`.
void append_source_training_log(const std::string& path, std::ostream& log) {
  const std::filesystem::path source_log = std::filesystem::path(path).parent_path() / "training.log";
  if (std::filesystem::exists(source_log)) {
    std::ifstream in(source_log);
    std::ostringstream trained;
    trained << in.rdbuf();
    log << "# the training log of " << path << ":\n" << trained.str();
  }
}

// motion-lab publish generator: the next version with a new truncation and/or refitted durations.
void publish_generator(PublishOptions& o, const CLI::App& cmd) {
  if (o.threads > 0) set_num_threads(o.threads);
  if (o.truncation) check_truncation(*o.truncation, "--truncation");
  if (!o.truncation && !o.refit_durations && !o.bowl_end_warp && !o.label_defaults) {
    throw CLI::ValidationError(
        "publish generator",
        "nothing to change: give --truncation, --refit-durations, --bowl-end-warp and/or --label-defaults");
  }
  const std::string path = resolve_model_path(o.model);
  GeneratorModel model = GeneratorModel::load(path);
  if (o.bowl_end_warp && model.schema().scene_inputs().size() != kSceneInputs) {
    throw CLI::ValidationError("--bowl-end-warp", "the generator has no scene inputs");
  }
  const double previous = model.default_truncation;
  model.default_truncation = o.truncation.value_or(previous);
  for (auto it = model.provenance.begin(); it != model.provenance.end();) {
    it = it->first.rfind(kEvaluationProvenancePrefix, 0) == 0 ? model.provenance.erase(it) : std::next(it);
  }
  std::vector<std::string> changes;
  if (o.truncation) {
    changes.push_back("default truncation " + format_truncation(previous) + " -> " + format_truncation(*o.truncation));
  }
  std::unique_ptr<ModelCorpus> data;
  if (o.refit_durations || o.evaluate || o.label_defaults) data = corpus_of(model, o.source);
  if (o.label_defaults) {
    model.set_label_defaults(with_label_defaults(model.schema(), data->split.train));
    changes.push_back("label defaults: " + model.schema().describe());
  }
  if (o.refit_durations) changes.push_back(refit_durations(model, *data));
  if (o.bowl_end_warp && !model.bowl_end_warp) {
    model.bowl_end_warp = true;
    changes.push_back("bowl-end warp on (bowl_end_warp.h)");
  }
  // Centre a (new or kept) motion term on the generator's motions at the new default truncation.
  model.calibrate_duration_motion_term(kDurationCalibrationSeed);
  model.provenance["derived_from"] = path;
  model.provenance["derived_change"] = join_list(changes, "; ");
  model.provenance["published_at"] = now_utc();

  std::vector<std::pair<std::string, std::string>> files;
  std::ostringstream log;
  log << run_log_header("publish generator", cmd);
  log << "\n# " << model.provenance["derived_change"] << " (weights, critic, schema and normalisation unchanged"
      << (o.refit_durations ? "" : ", and the duration model") << ")\n";
  if (o.evaluate) attach_evaluation(model, path, o, *data, files, log);
  append_source_training_log(path, log);
  files.emplace_back("training.log", log.str());
  json summary = o.target.write(model.to_checkpoint(), files, o.target.generator_decision(), false);
  summary["derived_from"] = path;
  summary["truncation"] = model.default_truncation;
  summary["changes"] = changes;
  std::cout << summary.dump() << "\n";
}

}  // namespace

void add_publish_generator_command(CLI::App& publish) {
  auto o = std::make_shared<PublishOptions>();
  CLI::App* cmd = publish.add_subcommand(
      "generator",
      "publish a trained generator as the next version of a model folder with a new default latent truncation "
      "and/or a refitted duration model (no retraining of the networks), measured by the generator evaluation "
      "and carrying its numbers");
  o->source.add_options(*cmd);
  cmd->add_option("--model", o->model, "the trained generator: a checkpoint file or a model folder (its latest)")
      ->required();
  cmd->add_option("--out", o->target.out,
                  "the model folder that gets the next version (a candidate when it has versions, unless --force)")
      ->required();
  o->target.add_options(*cmd, false);
  cmd->add_option("--truncation", o->truncation,
                  "the default latent truncation the new version serves with: 0 (none) or 0.1-10 (default: "
                  "the model's)")
      ->check(CLI::Number);
  cmd->add_flag("--refit-durations", o->refit_durations,
                "refit the duration model on the model's training split, with its motion term "
                "(duration_regression.h)");
  cmd->add_flag("--label-defaults", o->label_defaults,
                "give the condition fields a request may leave out (the bowl's size) the training trials' most "
                "common value as their default");
  cmd->add_flag("--bowl-end-warp", o->bowl_end_warp,
                "move each generated motion's bowl and hands so the bowl ends where the request asks "
                "(bowl_end_warp.h; a generator with scene inputs)");
  cmd->add_flag("!--no-eval", o->evaluate, "skip the evaluation (the version then carries no measured numbers)");
  add_evaluation_options(*cmd, o->evaluation);
  cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")->check(CLI::Range(0, 256));
  cmd->callback([o, cmd] { publish_generator(*o, *cmd); });
}

}  // namespace motion::lab
