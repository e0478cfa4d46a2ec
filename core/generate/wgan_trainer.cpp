#include "core/generate/wgan_trainer.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/generate/foot_contact_loss.h"
#include "core/generate/peak_speed_loss.h"
#include "core/generate/roughness_loss.h"
#include "core/generate/scene_condition.h"
#include "core/generate/scene_loss.h"
#include "core/generate/speed_loss.h"
#include "core/generate/swing_lift_loss.h"
#include "core/generate/torso_clearance_loss.h"
#include "core/mocap/naming/markers.h"

namespace motion {

namespace {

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

// The loop's options: the model's loss and cells, the rest as given.
GanTrainerOptions trainer_options(const GeneratorModel& model, const GanTrainingOptions& options) {
  GanTrainerOptions o;
  o.loss = model.variant() == GanVariant::kDcgan ? GanLoss::kDcgan : GanLoss::kWassersteinGp;
  o.epochs = options.epochs;
  o.batch_size = options.batch_size;
  o.n_critic = options.n_critic;
  o.gp_lambda = options.gp_lambda;
  o.learning_rate = options.learning_rate;
  o.beta1 = options.beta1;
  o.beta2 = options.beta2;
  o.real_label = options.real_label;
  o.seed = options.seed;
  o.max_critic_steps = options.max_critic_steps;
  o.mismatch_weight = options.mismatch_weight;
  o.mismatch_margin = options.mismatch_margin;
  o.aux_classifier_weight = options.aux_classifier_weight;
  o.cells = model.schema().cell_count();
  o.resume_from = options.resume_from;
  return o;
}

bool has_size(const ConditionSchema& schema) {
  return std::any_of(schema.fields().begin(), schema.fields().end(),
                     [](const ConditionField& f) { return f.name == "size"; });
}

void require(bool ok, const char* problem) {
  if (!ok) throw std::invalid_argument(std::string("train_gan: ") + problem);
}

// The motion terms of the generator's loss, in the order they are added, each
// checked when its weight is on.
std::vector<GeneratorLossTerm> motion_terms(const GeneratorModel& model, const GanTrainingSet& data,
                                            const GanTrainingOptions& options) {
  const FeatureNormalization& norm = model.normalization;
  const bool normalised = norm.features() == kFeatureCount;
  require(!(options.foot_contact_weight > 0) || normalised, "foot_contact_weight needs the model's normalisation");
  require(!(options.swing_lift_weight > 0) || normalised, "swing_lift_weight needs the model's normalisation");
  require(!(options.scene_weight > 0) || (model.schema().scene_inputs().size() == kSceneInputs && normalised),
          "scene_weight needs a generator with scene inputs and its normalisation");
  require(!(options.clearance_weight > 0) || normalised, "clearance_weight needs the model's normalisation");
  require(!(options.scene_height_weight > 0) ||
              (model.schema().scene_inputs().size() == kSceneInputs && normalised && has_size(model.schema())),
          "scene_height_weight needs a generator with scene inputs, the size in its condition and its normalisation");
  MarkerRoughness real{};
  if (options.roughness_weight > 0) {
    require(normalised && data.x.size(1) >= 3, "roughness_weight needs the model's normalisation and 3 frames or more");
    real = marker_roughness(data.x, norm);
    for (double& r : real) r = std::max(r, 1e-6);
  }
  MarkerStep real_step{};
  if (options.speed_weight > 0) {
    require(normalised, "speed_weight needs the model's normalisation");
    real_step = marker_step(data.x, norm);
  }
  MarkerPeak real_peak{};
  if (options.peak_speed_weight > 0) {
    require(normalised, "peak_speed_weight needs the model's normalisation");
    real_peak = marker_peak_step(data.x, norm);
  }
  return {
      {"foot_contact_loss", options.foot_contact_weight,
       [&norm, step = options.foot_contact_step_cm, lift = options.foot_contact_lift_cm](
           const TensorF& g, const TensorF&) { return foot_contact_loss(g, norm, step, lift); }},
      {"swing_lift_loss", options.swing_lift_weight,
       [&norm](const TensorF& g, const TensorF&) { return swing_lift_loss(g, norm); }},
      {"scene_end_loss", options.scene_weight,
       [&model](const TensorF& g, const TensorF& y) {
         return scene_end_loss(g, y, model.schema(), model.normalization);
       }},
      {"torso_clearance_loss", options.clearance_weight,
       [&norm](const TensorF& g, const TensorF&) { return torso_clearance_loss(g, norm); }},
      {"roughness_excess", options.roughness_weight,
       [&norm, real](const TensorF& g, const TensorF&) { return roughness_excess_loss(g, norm, real); }},
      {"scene_height_loss", options.scene_height_weight,
       [&model](const TensorF& g, const TensorF& y) {
         return scene_height_loss(g, y, model.schema(), model.normalization);
       }},
      {"speed_excess", options.speed_weight,
       [&norm, real_step](const TensorF& g, const TensorF&) { return speed_excess_loss(g, norm, real_step); }},
      {"peak_speed_shortfall", options.peak_speed_weight,
       [&norm, real_peak](const TensorF& g, const TensorF&) { return peak_speed_shortfall_loss(g, norm, real_peak); }},
  };
}

}  // namespace

GanTrainingResult train_gan(GeneratorModel& model, const GanTrainingSet& data, const GanTrainingOptions& options,
                            const TrainingCallback& progress, std::stop_token stop, const GanEpochCallback& on_epoch) {
  check_training_ranges(options);
  const GanTrainerOptions trainer = trainer_options(model, options);
  check_gan_training(model.generator(), model.critic(), data, trainer);
  const std::vector<GeneratorLossTerm> terms = motion_terms(model, data, options);
  return train_gan(model.generator(), model.critic(), data, trainer, terms, progress, std::move(stop), on_epoch);
}

}  // namespace motion
