// A trained motion generator as the product ships it (study chapter 6): the
// generator and critic networks of spec/architectures.md (the critic is kept
// so training can resume), the condition schema, the z-score statistics of
// the training data, a duration model and the provenance, in one checkpoint:
//   tensors   generator.<name>, critic.<name> (Module state names, batch-norm
//             buffers included)
//   metadata  model.kind = generator, generator.variant = wgan-gp |
//             wgan-gp-bn | dcgan, generator.z_dim, condition.* (schema),
//             normalization.*, duration.*, provenance.*
//
// Duration. The networks are the reference ones, unchanged (so their
// weights stay loadable and comparable with the goldens). The duration of
// the carry is modelled separately (duration_model.h): per condition cell a
// log-normal of the genuine training trials' durations, with, in models
// trained or published since the motion term exists, a term that makes a
// generated duration follow the generated motion (metadata duration.motion.*;
// absent: the cell model alone, as in older checkpoints).
//
// Determinism. generate() draws every random number from its own
// std::mt19937_64 seeded with the caller's seed, through the raw 64-bit
// output (uniform01 of random_draws.h and Box-Muller), never from
// implementation-defined std:: distributions: motion i of a call uses
// mt19937_64(derive_seed(seed, i)), z_dim normals for z and then one normal
// for the duration (so motion i's random numbers do not depend on count; its
// positions agree only to float rounding, since the GEMM's blocking follows
// the batch size, and so does its duration when a motion term reads those
// positions; without one the duration is exact). The network runs in fixed
// chunks of 64 motions. Same model, labels, seed, count, truncation (and
// build and thread count) -> bit-identical motions.
//
// Truncation (the "truncation trick" of BigGAN, Brock et al. 2019). With a
// threshold t > 0 every z component is a standard normal truncated to
// [-t, t]: a draw outside is discarded and drawn again from the same stream
// (so the number of raw draws, and the duration's normal after them, depend
// on t). Smaller t trades variety within a label for motions closer to the
// label's typical one; t = 0 samples the plain normal. The model stores a
// default (metadata generator.truncation, chosen when the model is
// published, 0 when absent); a caller may override it per call.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/generate/condition_schema.h"
#include "core/generate/duration_model.h"
#include "core/generate/scene_condition.h"
#include "core/io/checkpoint.h"
#include "core/mocap/preprocessing/normalization.h"
#include "core/models/critic.h"
#include "core/models/generator.h"
#include "core/random/random.h"

namespace motion {

// The study's configurations (chapter 6):
//   kWganGp    WGAN-GP, no batch norm anywhere (the study's choice);
//   kWganGpBn  WGAN-GP with batch norm in the generator (ablation, 6.2.2);
//   kDcgan     batch norm in generator and discriminator, BCE with a sigmoid
//              output (on the logits) and real labels 0.9 (ablation, 6.1).
enum class GanVariant { kWganGp, kWganGpBn, kDcgan };
std::string to_string(GanVariant variant);
GanVariant parse_gan_variant(const std::string& name);  // throws std::invalid_argument

// The generator's output layer (metadata generator.output; absent: markers):
//   kMarkers       the reference network's 48 marker columns;
//   kRigidMarkers  42 parameters through a RigidMarkerOutput
//                  (core/models/rigid_marker_output.h): head, thorax and
//                  pelvis markers rigid by construction. Its template and
//                  statistics are fitted on the training set (fit_rigid_output).
//   kRigidGrounded the same with the toes kept above the training motions'
//                  floor (a low quantile of their toe heights) by construction.
//   kRigidReach    the same and the hands kept within reach of their
//                  shoulders (a high quantile of the training motions'
//                  hand-to-shoulder distances) by construction.
//   kRigidLegs     the same and the toes kept within their legs' reach of
//                  the hip markers, so the feet travel with the body.
enum class GeneratorOutput { kMarkers, kRigidMarkers, kRigidGrounded, kRigidReach, kRigidLegs };
std::string to_string(GeneratorOutput output);
GeneratorOutput parse_generator_output(const std::string& name);  // throws std::invalid_argument
// Every output layer's name (what parse_generator_output accepts).
const std::vector<std::string>& generator_output_names();

// One standard normal from two raw draws (Box-Muller, cosine branch; the
// sine branch is discarded so every normal costs exactly two draws).
double standard_normal(Rng& rng);

// Truncation thresholds a caller may ask for: 0 (none) or within these bounds
// (below 0.1 almost every draw would be discarded; above 10 no normal this
// generator can produce is cut).
inline constexpr double kMinTruncation = 0.1;
inline constexpr double kMaxTruncation = 10.0;
// Throws std::invalid_argument naming `what` unless t is 0 or in
// [kMinTruncation, kMaxTruncation].
void check_truncation(double t, const std::string& what);

// `z_dim` latent components from `rng`: standard normals, each truncated to
// [-t, t] by redrawing when truncation t > 0 (see the header comment).
std::vector<float> draw_latent(Rng& rng, int64_t z_dim, double truncation);

struct GeneratedMotion {
  Trial trial;        // canonical 16 markers in metres; 32 frames over the duration, or resampled
  double duration_s;  // of the carry
  ConditionLabels labels;
};

class GeneratorModel {
 public:
  // Fresh networks (PyTorch-default initialisation from init_seed), eval mode.
  GeneratorModel(ConditionSchema schema, GanVariant variant, uint64_t init_seed,
                 GeneratorOutput output = GeneratorOutput::kMarkers);

  const ConditionSchema& schema() const { return schema_; }
  // Takes `schema`'s field defaults; std::invalid_argument unless it is the model's schema but for them.
  void set_label_defaults(const ConditionSchema& schema);
  GanVariant variant() const { return variant_; }
  GeneratorOutput output() const { return output_; }
  // kRigidMarkers, kRigidGrounded, kRigidReach: fits the output layer's template and statistics on the
  // normalised training motions (N, 32, 48) with `normalization` (set it
  // first); std::logic_error for a kMarkers model.
  void fit_rigid_output(const TensorF& x_normalised);
  int64_t z_dim() const { return generator_->config().z_dim; }
  Generator<float>& generator() const { return *generator_; }
  Critic<float>& critic() const { return *critic_; }

  FeatureNormalization normalization;  // of the training data (48 features)
  DurationModel durations;
  std::map<std::string, std::string> provenance;  // provenance.<key>
  // The truncation generate() uses when the caller gives none (0 or within
  // [kMinTruncation, kMaxTruncation]; checked by to_checkpoint/from_checkpoint).
  double default_truncation = 0;
  // With scene inputs: generate() moves each motion's bowl and hands so the
  // bowl ends where the request asks (bowl_end_warp.h); metadata
  // generator.bowl_end_warp. Off: the network's motions as they are.
  bool bowl_end_warp = false;

  // The carry distance a request's scene inputs ask for (bowl_end_x_m,
  // bowl_end_y_m; their defaults when absent); 0 for a model without them.
  double carry_distance_m(const ConditionLabels& labels) const;
  // The scene inputs of a request (their defaults when absent), in the
  // schema's order; for a model with scene inputs.
  SceneValues requested_scene(const ConditionLabels& labels) const;
  // The rigid-reach output layer's hand reaches (LHND, RHND; metres), if it has them.
  std::optional<std::array<double, 2>> hand_reach() const;

  // `count` motions for `labels` (empty for an unconditional model; scene
  // inputs as decimal text, condition_schema.h, refused outside their range). With
  // output_rate_hz > 0 the 32 frames are resampled over duration_s at that
  // rate (linear interpolation, floor(duration * rate) + 1 frames), so the
  // motion plays back in real time; otherwise the trial holds the 32 frames
  // at rate 31 / duration_s (as sample_synthesis). Thread-safe (eval mode, no
  // graph); throws std::invalid_argument for bad labels (condition_schema.h)
  // and for a bad truncation, and std::logic_error for a model without
  // normalisation. `truncation` unset: default_truncation.
  std::vector<GeneratedMotion> generate(const ConditionLabels& labels, uint64_t seed, int64_t count,
                                        double output_rate_hz = 0,
                                        std::optional<double> truncation = std::nullopt) const;
  // The same for a batch of (possibly different) labels, one motion each,
  // motion i from derive_seed(seed, i); used by the evaluation.
  std::vector<GeneratedMotion> generate_each(const std::vector<ConditionLabels>& labels, uint64_t seed,
                                             std::optional<double> truncation = std::nullopt) const;
  // One motion per entry, motion i of labels[i] from the Rng seeded with
  // seeds[i] (generate(labels, seed, count) is this with derive_seed(seed, i)):
  // a server batching the requests of many callers. Validates every entry
  // first, as generate().
  std::vector<GeneratedMotion> generate_seeded(const std::vector<ConditionLabels>& labels,
                                               const std::vector<uint64_t>& seeds, double output_rate_hz = 0,
                                               std::optional<double> truncation = std::nullopt) const;

  Checkpoint to_checkpoint() const;
  // Throws CheckpointError (naming `source`) for a checkpoint that is not a
  // generator, has malformed settings, or whose tensors do not fit.
  static GeneratorModel from_checkpoint(const Checkpoint& checkpoint, const std::string& source);
  void save(const std::string& path) const;  // atomic
  static GeneratorModel load(const std::string& path);

  // Centres the duration model's motion term on this generator's motions:
  // per cell, the mean offset over `per_cell` motions (seeded, at the default
  // truncation). No-op without an active term.
  void calibrate_duration_motion_term(uint64_t seed, int64_t per_cell = 256);

  // Copies the weights (and buffers) of `other`, which must have the same
  // schema and variant (for resuming); CheckpointError otherwise.
  void load_weights(const GeneratorModel& other);

 private:
  // The generator's normalised output (count, 32, 48) for motions [begin,
  // begin + count) of labels/seeds: z from draw_latent on each motion's Rng,
  // then that Rng's next normal into duration_normals.
  TensorF forward_chunk(const std::vector<ConditionLabels>& labels, const std::vector<uint64_t>& seeds, int64_t begin,
                        int64_t count, double truncation, std::vector<double>& duration_normals) const;
  std::vector<GeneratedMotion> generate_from(const std::vector<ConditionLabels>& labels,
                                             const std::vector<uint64_t>& seeds, double output_rate_hz,
                                             std::optional<double> truncation) const;

  ConditionSchema schema_;
  GanVariant variant_;
  GeneratorOutput output_;
  std::shared_ptr<Generator<float>> generator_;
  std::shared_ptr<Critic<float>> critic_;
};

}  // namespace motion
