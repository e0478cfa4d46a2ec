#include "core/generate/generator_run.h"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "core/generate/held_out_scene_grid.h"
#include "core/io/checkpoint.h"
#include "core/io/comma_list.h"
#include "core/io/utc_time.h"
#include "core/random/random.h"

namespace motion {

namespace {

AugmentationOptions run_augmentation(int copies, bool about_floor, double spread) {
  AugmentationOptions augmentation = AugmentationOptions::synthesis();
  augmentation.copies = copies;
  augmentation.scale_about_floor = about_floor;
  augmentation.scale_min = 1 - spread;
  augmentation.scale_max = 1 + spread;
  return augmentation;
}

const std::string& provenance_of(const GeneratorModel& model, const char* key) {
  const auto it = model.provenance.find(key);
  if (it == model.provenance.end()) {
    throw std::invalid_argument(std::string("the model's provenance has no '") + key + "'");
  }
  return it->second;
}

void record_settings(GeneratorModel& model, const GeneratorRunOptions& o, const GeneratorRunSetup& s,
                     const std::string& corpus_description, std::size_t rejected) {
  auto& p = model.provenance;
  p["corpus"] = corpus_description;
  p["seed"] = std::to_string(o.seed);
  p["variant"] = to_string(o.variant);
  p["condition"] = model.schema().describe();
  p["scene_inputs"] = model.schema().scene_inputs().empty() ? "none" : "bowl end (start frame), table heights";
  p["held_out_participants"] = join_list(s.split.held_out);
  p["train_trials"] = std::to_string(s.split.train.size());
  p["test_trials"] = std::to_string(s.split.test.size());
  p["train_samples"] = std::to_string(s.data.size());
  p["augmentation"] = std::to_string(o.augment_factor) + "x";
  p["scale_centre"] = scale_centre_name(o.scale_about_floor);
  // Every hyperparameter under its name; the held-out participants are
  // recorded by name above, the augmentation as "<copies>x".
  for (const GanHyperparameter& h : kGanHyperparameters) {
    if (h.name == "held_out_participants" || h.name == "augmentation_factor") continue;
    p[std::string(h.name)] = gan_number_text(gan_hyperparameter_value(o, h));
  }
  p["output"] = to_string(o.output);
  p["rejected_trials"] = std::to_string(rejected);
  p["duration_model"] = "lognormal per condition cell, fitted on the training trials";
}

}  // namespace

bool parse_scale_centre(const std::string& name) {
  if (name == "trunk") return false;
  if (name == "floor") return true;
  throw std::invalid_argument("must be trunk or floor (got '" + name + "')");
}

const char* scale_centre_name(bool about_floor) { return about_floor ? "floor" : "trunk"; }

namespace {

// Calls f with the member of `options` that holds hyperparameter `name`.
template <typename Options, typename F>
void with_member(Options& options, std::string_view name, F&& f) {
  if (with_training_member(options.training, name, f)) return;
  if (name == "augmentation_factor") return f(options.augment_factor);
  if (name == "scale_spread") return f(options.scale_spread);
  if (name == "held_out_participants") return f(options.held_out_participants);
  throw std::logic_error("no option holds generator hyperparameter '" + std::string(name) + "'");
}

}  // namespace

double gan_hyperparameter_value(const GeneratorRunOptions& options, const GanHyperparameter& h) {
  double value = 0;
  with_member(options, h.name, [&value](const auto& member) { value = static_cast<double>(member); });
  return value;
}

void set_gan_hyperparameter(GeneratorRunOptions& options, const GanHyperparameter& h, double value) {
  check_gan_hyperparameter(h, value);
  with_member(options, h.name, [value](auto& member) { member = static_cast<std::decay_t<decltype(member)>>(value); });
}

void check_gan_hyperparameters(const GeneratorRunOptions& options) {
  for (const GanHyperparameter& h : kGanHyperparameters) {
    try {
      check_gan_hyperparameter(h, gan_hyperparameter_value(options, h));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(h.name) + ": " + e.what());
    }
  }
}

GeneratorResume load_generator_resume(const std::string& path) {
  const Checkpoint checkpoint = load_checkpoint(path);
  return {path, GeneratorModel::from_checkpoint(checkpoint, path), GanResumeState::from_checkpoint(checkpoint)};
}

void GeneratorResume::drop_auxiliary_and_draws() {
  state.auxiliary_weights.clear();
  state.auxiliary = AdamState{};
  state.draws.reset();
  state.critic_steps_since_generator = 0;
  state.order.clear();
}

namespace {

// `schema` with the field defaults `resumed` has (a model may predate them).
ConditionSchema with_defaults_of(const ConditionSchema& schema, const ConditionSchema& resumed) {
  std::vector<ConditionField> fields = schema.fields();
  for (ConditionField& f : fields) {
    f.default_value.clear();
    for (const ConditionField& r : resumed.fields())
      if (r.name == f.name) f.default_value = r.default_value;
  }
  return ConditionSchema(std::move(fields), schema.scene_inputs());
}

// What a resumed run continued from its checkpoint, for its provenance.
std::string resumed_text(const GanResumeState& state) {
  if (state.empty()) return " (weights; Adam restarted)";
  if (!state.draws) return " (weights and Adam state)";
  return state.has_auxiliary() ? " (weights, Adam states, auxiliary classifier and draws)"
                               : " (weights, Adam states and draws)";
}

}  // namespace

GeneratorRunSetup set_up_generator_run(const SynthesisCorpus& corpus, const GeneratorRunOptions& options,
                                       const std::string& corpus_description, const GeneratorResume* resume) {
  check_gan_hyperparameters(options);
  SynthesisSplit split = split_synthesis_corpus(corpus, options.held_out_participants, options.seed);
  const std::size_t before_grid = split.train.size();
  if (options.scene_inputs || (resume && !resume->model.schema().scene_inputs().empty())) {
    split.train = without_held_out_scenes(split.train);
  }
  const std::size_t near_grid = before_grid - split.train.size();
  ConditionSchema schema =
      options.condition.empty() ? ConditionSchema() : ConditionSchema::from_field_names(options.condition);
  if (resume && !resume->model.schema().scene_inputs().empty()) {
    schema = resume->model.schema();  // the ranges it was trained on
  } else if (options.scene_inputs) {
    schema = with_scene_inputs(schema, split.train);
  }
  schema = resume ? with_defaults_of(schema, resume->model.schema()) : with_label_defaults(schema, split.train);
  GeneratorModel model(schema, options.variant, derive_seed(options.seed, 2), options.output);
  if (resume) {
    model.load_weights(resume->model);
    model.normalization = resume->model.normalization;
    model.default_truncation = resume->model.default_truncation;
  }
  if (options.truncation) model.default_truncation = *options.truncation;
  const AugmentationOptions augmentation =
      run_augmentation(options.augment_factor, options.scale_about_floor, options.scale_spread);
  GanTrainingSet data =
      build_gan_training_set(split.train, schema, augmentation, derive_seed(options.seed, 1), model.normalization);
  if (model.output() != GeneratorOutput::kMarkers && !resume) model.fit_rigid_output(data.x);
  model.durations = fit_duration_model(split.train, schema, &model.normalization);

  GanTrainingOptions training = options.training;
  training.seed = derive_seed(options.seed, 3);
  training.resume_from = resume ? resume->state : GanResumeState{};
  GeneratorRunSetup setup{std::move(split), std::move(model), std::move(data), std::move(training)};
  record_settings(setup.model, options, setup, corpus_description, corpus.rejected.size());
  if (!setup.model.schema().scene_inputs().empty()) {
    setup.model.provenance["held_out_scene_grid"] = std::to_string(held_out_scene_grid().size()) + " scenes, " +
                                                    std::to_string(near_grid) + " training trials near them dropped";
  }
  if (resume) {
    setup.model.provenance["resumed_from"] = resume->path + resumed_text(resume->state);
  }
  return setup;
}

GanTrainingSet training_set_of(const GeneratorModel& model, const std::vector<const SynthesisTrial*>& train) {
  const std::string& copies = provenance_of(model, "augmentation");
  std::size_t end = 0;
  const int factor = std::stoi(copies, &end);
  if (end + 1 != copies.size() || copies.back() != 'x' || factor < 1) {
    throw std::invalid_argument("the model's provenance 'augmentation' is not '<copies>x' (got '" + copies + "')");
  }
  const uint64_t seed = std::stoull(provenance_of(model, "seed"));
  const AugmentationOptions augmentation =
      run_augmentation(factor, parse_scale_centre(provenance_of(model, "scale_centre")),
                       std::stod(provenance_of(model, "scale_spread")));
  FeatureNormalization normalization = model.normalization;
  return build_gan_training_set(train, model.schema(), augmentation, derive_seed(seed, 1), normalization);
}

void finish_generator_run(GeneratorModel& model, const GanTrainingResult& r, int epochs_requested, bool interrupted) {
  model.calibrate_duration_motion_term(kDurationCalibrationSeed);  // on the trained generator
  auto& p = model.provenance;
  p["epochs_run"] = std::to_string(r.epochs_run);
  if (interrupted) {
    p["stopped"] = "interrupted after " + std::to_string(r.epochs_run) + " of " + std::to_string(epochs_requested) +
                   " epochs (" + std::to_string(r.critic_steps) + " critic steps)";
  }
  const double per_step = r.critic_steps > 0 ? r.seconds / static_cast<double>(r.critic_steps) : 0.0;
  p["critic_steps"] = std::to_string(r.critic_steps);
  p["generator_steps"] = std::to_string(r.generator_steps);
  p["training_seconds"] = std::to_string(r.seconds);
  p["seconds_per_critic_step"] = std::to_string(per_step);
  p["trained_at"] = now_utc();
}

namespace {

// The training log's columns after the epoch: the loop's metrics up to the critic steps, the
// elapsed time, then the motion terms (foot contact always present, the others 0 when absent).
constexpr std::array<const char*, 8> kLoopColumns{"critic_loss",       "wasserstein",  "gradient_penalty",
                                                  "generator_loss",    "mismatch_gap", "aux_loss_real",
                                                  "aux_accuracy_fake", "critic_steps"};
constexpr std::array<const char*, 7> kOptionalTermColumns{
    "scene_end_loss", "torso_clearance_loss", "roughness_excess",    "scene_height_loss",
    "speed_excess",   "swing_lift_loss",      "peak_speed_shortfall"};
constexpr const char* kFootContactColumn = "foot_contact_loss";

}  // namespace

std::string generator_training_log_header() {
  std::string header = "epoch";
  for (const char* c : kLoopColumns) header += std::string(",") + c;
  header += std::string(",elapsed_s,") + kFootContactColumn;
  for (const char* c : kOptionalTermColumns) header += std::string(",") + c;
  return header + "\n";
}

std::string generator_training_log_row(const TrainingProgress& e) {
  std::ostringstream row;
  row << e.epoch;
  for (const char* c : kLoopColumns) row << "," << e.metrics.at(c);
  row << "," << e.elapsed_s << "," << e.metrics.at(kFootContactColumn);
  for (const char* c : kOptionalTermColumns) row << "," << (e.metrics.count(c) ? e.metrics.at(c) : 0.0);
  row << "\n";
  return row.str();
}

}  // namespace motion
