// The numeric hyperparameters of a generator training run, each described
// once: its name (the field of motion.proto's GeneratorHyperparameters and
// the key of the model's provenance), its command-line flag (motion-lab train
// generator, motionctl train --target generator), default, range and help.
// motiond's Train job, both command lines, the trainer's option defaults and
// the run's provenance are derived from this table.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

namespace motion {

struct GanHyperparameter {
  std::string_view name;  // snake_case: the proto field, the provenance key
  std::string_view flag;  // without the leading "--"
  double default_value;
  double min, max;  // the range, both ends included unless above_min
  bool integer;
  bool above_min;  // (min, max]
  bool in_proto;   // a GeneratorHyperparameters field (motiond's Train job can set it)
  std::string_view help;
};

inline constexpr auto kGanHyperparameters = std::to_array<GanHyperparameter>({
    {"epochs", "epochs", 200, 1, 100000, true, false, true, "epochs (passes of the critic over the augmented set)"},
    {"batch_size", "batch", 64, 1, 4096, true, false, true, "mini-batch size"},
    {"n_critic", "n-critic", 15, 1, 1000, true, false, true, "critic batches per generator step"},
    {"learning_rate", "lr", 1e-4, 0, 1, false, true, true, "Adam learning rate (betas 0.5, 0.9)"},
    {"gp_lambda", "lambda", 10, 0, 1000, false, false, true, "gradient-penalty weight"},
    {"augmentation_factor", "augment-factor", 27, 1, 64, true, false, true,
     "copies per training trial (the original is one)"},
    {"scale_spread", "scale-spread", 0.15, 0, 0.5, false, false, true,
     "augmentation scales by a factor uniform in 1 +/- this (the study's 0.15)"},
    {"held_out_participants", "held-out", 3, 0, 12, true, false, true,
     "participants held out for evaluation (0: none)"},
    {"max_critic_steps", "max-critic-steps", 0, 0, 1099511627776.0, true, false, true,
     "stop after this many critic steps (0: no limit; smoke runs)"},
    {"mismatch_weight", "mismatch-weight", 0, 0, 0.99, false, false, true,
     "matching-aware critic: weight of real motions with a wrong condition among the fakes (0: the study's loss)"},
    {"mismatch_margin", "mismatch-margin", 0, 0, 1000, false, false, true,
     "WGAN-GP: make the mismatch term a hinge with this margin (0: linear, unbounded)"},
    {"aux_classifier_weight", "aux-classifier-weight", 0, 0, 1000, false, false, true,
     "weight of an auxiliary classifier's cross-entropy on generated motions against the cell they were asked for "
     "(trained on real motions; 0: the study's loss)"},
    {"foot_contact_weight", "foot-contact-weight", 0, 0, 1000, false, false, true,
     "weight of the foot-contact loss on generated motions (planted toes' sliding, cm^2 per step; 0: the study's "
     "loss)"},
    {"foot_contact_step_cm", "foot-contact-step", 0, 0, 1000, false, false, true,
     "the foot-contact loss counts a toe's step near the floor as planted only when it also moves less than this "
     "(cm per frame step; a faster step is a swing; 0: every step near the floor)"},
    {"foot_contact_lift_cm", "foot-contact-lift", 0, 0, 100, false, false, true,
     "the foot-contact loss weighs a step by how near the floor the toe is, from 1 at its lowest to 0 this far above "
     "it, and lets the gradient lift a moving toe (cm; 0: a constant mask of the steps within 2 cm)"},
    {"swing_lift_weight", "swing-lift-weight", 0, 0, 1000, false, false, true,
     "weight of the swing-lift loss: a toe moving 1.5 cm or more per frame step lifts one end of the step 2.5 cm "
     "above its lowest (swing_lift_loss.h; cm^2 per moving step; 0: off)"},
    {"scene_weight", "scene-weight", 0, 0, 1e6, false, false, true,
     "weight of the scene loss: the bowl ends where the condition asks (scene_loss.h; needs scene inputs; 0: off)"},
    {"clearance_weight", "clearance-weight", 0, 0, 1000, false, false, true,
     "weight of the torso clearance loss: hands and bowl kept out of the torso (cm^2 per motion; "
     "torso_clearance_loss.h; 0: off)"},
    {"roughness_weight", "roughness-weight", 0, 0, 1000, false, false, true,
     "weight of the roughness loss: no more frame-to-frame jitter than the real training motions (roughness_loss.h; "
     "0: off)"},
    {"scene_height_weight", "scene-height-weight", 0, 0, 1e6, false, false, true,
     "weight of the scene height loss: the bowl starts and ends on the requested tables' heights (scene_loss.h; needs "
     "scene inputs and the size in the condition; 0: off)"},
    {"speed_weight", "speed-weight", 0, 0, 1000, false, false, true,
     "weight of the speed loss: markers travel no further per frame than in the real training motions "
     "(speed_loss.h; 0: off)"},
    {"peak_speed_weight", "peak-speed-weight", 0, 0, 1000, false, false, true,
     "weight of the peak speed loss: each marker's fastest frame step in a motion is as fast as in the real training "
     "motions (peak_speed_loss.h; 0: off)"},
});

// The entry named `name`; at compile time an unknown name does not compile.
constexpr const GanHyperparameter& gan_hyperparameter(std::string_view name) {
  for (const GanHyperparameter& h : kGanHyperparameters) {
    if (h.name == name) return h;
  }
  throw std::invalid_argument("unknown generator hyperparameter");
}

constexpr double gan_default(std::string_view name) { return gan_hyperparameter(name).default_value; }

// "[1, 100000]", or "(0, 1]" for a range above its minimum.
std::string gan_range_text(const GanHyperparameter& h);

// Throws std::invalid_argument "must be in [min, max] (got v)" (or "must be a
// whole number ...") unless `value` is in h's range.
void check_gan_hyperparameter(const GanHyperparameter& h, double value);

// A number as a person writes it: 200, 0.15, 1e-05.
std::string gan_number_text(double value);

// What is wrong with `text` as a value of h (not a number, or outside its
// range), or "" when it is a valid value: for the command lines' validators.
std::string gan_hyperparameter_text_problem(const GanHyperparameter& h, const std::string& text);

// Every entry's default, in the table's order.
constexpr std::array<double, kGanHyperparameters.size()> gan_defaults() {
  std::array<double, kGanHyperparameters.size()> values{};
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = kGanHyperparameters[i].default_value;
  return values;
}

}  // namespace motion
