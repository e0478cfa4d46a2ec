#include "core/generate/generator_model.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/autograd/grad_mode.h"
#include "core/generate/bowl_end_warp.h"
#include "core/generate/scene_condition.h"
#include "core/io/comma_list.h"
#include "core/io/metadata_numbers.h"
#include "core/mocap/naming/markers.h"
#include "core/mocap/preprocessing/sampling.h"
#include "core/ops/gemm_invariant.h"

namespace motion {
namespace {

constexpr int64_t kGenerateChunk = 64;

GeneratorConfig generator_config(const ConditionSchema& schema, GanVariant variant, GeneratorOutput output) {
  GeneratorConfig c;
  c.cond_dim = schema.dim();
  c.batch_norm = variant != GanVariant::kWganGp;
  c.rigid_output = output != GeneratorOutput::kMarkers;
  c.grounded_toes = output == GeneratorOutput::kRigidGrounded || output == GeneratorOutput::kRigidReach ||
                    output == GeneratorOutput::kRigidLegs;
  c.hands_within_reach = output == GeneratorOutput::kRigidReach || output == GeneratorOutput::kRigidLegs;
  c.legs_within_reach = output == GeneratorOutput::kRigidLegs;
  return c;
}

CriticConfig critic_config(const ConditionSchema& schema, GanVariant variant) {
  CriticConfig c;
  c.cond_dim = schema.dim();
  c.batch_norm = variant == GanVariant::kDcgan;
  return c;
}

void copy_state(const Module<float>& from, const Module<float>& to, const std::string& what) {
  const auto a = from.state();
  const auto b = to.state();
  Checkpoint c;
  for (const auto& [name, t] : a) c.tensors.emplace_back(name, t);
  try {
    assign_named_tensors(c, b);
  } catch (const CheckpointError& e) {
    throw CheckpointError(what + ": " + e.what());
  }
}

}  // namespace

std::string to_string(GanVariant v) {
  switch (v) {
    case GanVariant::kWganGp:
      return "wgan-gp";
    case GanVariant::kWganGpBn:
      return "wgan-gp-bn";
    case GanVariant::kDcgan:
      return "dcgan";
  }
  return "?";
}

GanVariant parse_gan_variant(const std::string& name) {
  if (name == "wgan-gp") return GanVariant::kWganGp;
  if (name == "wgan-gp-bn") return GanVariant::kWganGpBn;
  if (name == "dcgan") return GanVariant::kDcgan;
  throw std::invalid_argument("unknown generator variant '" + name + "' (wgan-gp, wgan-gp-bn, dcgan)");
}

void check_truncation(double t, const std::string& what) {
  if (t == 0 || (t >= kMinTruncation && t <= kMaxTruncation)) return;
  std::ostringstream message;
  message << what << ": must be 0 (no truncation) or in [" << kMinTruncation << ", " << kMaxTruncation << "] (got " << t
          << ")";
  throw std::invalid_argument(message.str());
}

std::vector<float> draw_latent(Rng& rng, int64_t z_dim, double truncation) {
  check_truncation(truncation, "truncation");
  std::vector<float> z(static_cast<std::size_t>(z_dim));
  for (float& component : z) {
    double v = standard_normal(rng);
    // At t = 0.1 a draw is kept with probability 0.08, so this ends quickly.
    if (truncation > 0) {
      while (std::abs(v) > truncation) v = standard_normal(rng);
    }
    component = static_cast<float>(v);
  }
  return z;
}

// ---- GeneratorModel

std::string to_string(GeneratorOutput output) {
  switch (output) {
    case GeneratorOutput::kRigidMarkers:
      return "rigid-markers";
    case GeneratorOutput::kRigidGrounded:
      return "rigid-grounded";
    case GeneratorOutput::kRigidReach:
      return "rigid-reach";
    case GeneratorOutput::kRigidLegs:
      return "rigid-legs";
    case GeneratorOutput::kMarkers:
      break;
  }
  return "markers";
}

namespace {

// Every output layer, in the order generator_output_names() lists their names.
constexpr GeneratorOutput kGeneratorOutputs[] = {GeneratorOutput::kMarkers, GeneratorOutput::kRigidMarkers,
                                                 GeneratorOutput::kRigidGrounded, GeneratorOutput::kRigidReach,
                                                 GeneratorOutput::kRigidLegs};

}  // namespace

const std::vector<std::string>& generator_output_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const GeneratorOutput o : kGeneratorOutputs) n.push_back(to_string(o));
    return n;
  }();
  return names;
}

GeneratorOutput parse_generator_output(const std::string& name) {
  const std::vector<std::string>& names = generator_output_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    throw std::invalid_argument("unknown generator output '" + name + "' (" + join_list(names, ", ") + ")");
  }
  return kGeneratorOutputs[it - names.begin()];
}

GeneratorModel::GeneratorModel(ConditionSchema schema, GanVariant variant, uint64_t init_seed, GeneratorOutput output)
    : schema_(std::move(schema)), variant_(variant), output_(output) {
  Rng rng(init_seed);
  generator_ = std::make_shared<Generator<float>>(generator_config(schema_, variant_, output_), rng);
  critic_ = std::make_shared<Critic<float>>(critic_config(schema_, variant_), rng);
  generator_->set_training(false);
  critic_->set_training(false);
}

std::vector<GeneratedMotion> GeneratorModel::generate(const ConditionLabels& labels, uint64_t seed, int64_t count,
                                                      double output_rate_hz, std::optional<double> truncation) const {
  if (count < 0) throw std::invalid_argument("generate: count must be >= 0");
  schema_.encode(labels);  // validate before any work
  schema_.check_scene_ranges(labels);
  std::vector<ConditionLabels> all(static_cast<std::size_t>(count), labels);
  std::vector<uint64_t> seeds;
  for (int64_t i = 0; i < count; ++i) seeds.push_back(derive_seed(seed, static_cast<uint64_t>(i)));
  return generate_from(all, seeds, output_rate_hz, truncation);
}

std::vector<GeneratedMotion> GeneratorModel::generate_each(const std::vector<ConditionLabels>& labels, uint64_t seed,
                                                           std::optional<double> truncation) const {
  std::vector<uint64_t> seeds;
  for (std::size_t i = 0; i < labels.size(); ++i) seeds.push_back(derive_seed(seed, i));
  return generate_from(labels, seeds, 0, truncation);
}

std::vector<GeneratedMotion> GeneratorModel::generate_seeded(const std::vector<ConditionLabels>& labels,
                                                             const std::vector<uint64_t>& seeds, double output_rate_hz,
                                                             std::optional<double> truncation) const {
  if (labels.size() != seeds.size()) throw std::invalid_argument("generate: one seed per motion");
  for (const ConditionLabels& l : labels) {
    schema_.encode(l);
    schema_.check_scene_ranges(l);
  }
  return generate_from(labels, seeds, output_rate_hz, truncation);
}

std::vector<GeneratedMotion> GeneratorModel::generate_from(const std::vector<ConditionLabels>& asked,
                                                           const std::vector<uint64_t>& seeds, double output_rate_hz,
                                                           std::optional<double> truncation) const {
  // The fields a request may leave out take the schema's defaults, and each motion carries them.
  std::vector<ConditionLabels> labels;
  labels.reserve(asked.size());
  for (const ConditionLabels& l : asked) labels.push_back(schema_.with_defaults(l));
  const double threshold = truncation.value_or(default_truncation);
  check_truncation(threshold, "generate: truncation");
  if (normalization.features() != kFeatureCount) {
    throw std::logic_error("generate: the model has no normalisation statistics (untrained)");
  }
  if (!durations.fitted()) throw std::logic_error("generate: the model has no duration model (untrained)");
  if (generator_->training()) throw std::logic_error("generate: the generator is in training mode");
  if (!(output_rate_hz >= 0) || output_rate_hz > 10000) {
    throw std::invalid_argument("generate: output rate must be in (0, 10000] Hz, or 0 for the 32 frames");
  }
  NoGradGuard no_grad;
  const int64_t n = static_cast<int64_t>(labels.size());
  std::vector<GeneratedMotion> out;
  out.reserve(labels.size());
  for (int64_t begin = 0; begin < n; begin += kGenerateChunk) {
    const int64_t b = std::min(kGenerateChunk, n - begin);
    std::vector<double> normals;
    const TensorF x = forward_chunk(labels, seeds, begin, b, threshold, normals);
    const int64_t frames = x.shape()[1];
    for (int64_t i = 0; i < b; ++i) {
      const auto k = static_cast<std::size_t>(begin + i);
      const float* motion = x.data() + i * frames * kFeatureCount;
      // The duration follows the motion (normalised, before it is undone) when the model has a motion term.
      const double d = durations.sample(schema_.cell_index(labels[k]), normals[static_cast<std::size_t>(i)],
                                        frames * kFeatureCount == kDurationMotionValues ? motion : nullptr,
                                        carry_distance_m(labels[k]));
      FeatureMatrix f(frames, kFeatureCount);
      std::copy_n(motion, frames * kFeatureCount, f.data());
      normalization.invert(f);
      if (bowl_end_warp) warp_bowl_end(f, requested_scene(labels[k]), hand_reach());
      Trial t = from_feature_matrix(f, static_cast<double>(frames - 1) / d, "generated-" + std::to_string(k));
      for (const ConditionField& field : schema_.fields()) trial_label(t.labels, field.name) = labels[k].at(field.name);
      if (output_rate_hz > 0) {
        std::vector<double> times;
        const auto count = static_cast<int64_t>(std::floor(d * output_rate_hz)) + 1;
        for (int64_t j = 0; j < count; ++j) times.push_back(static_cast<double>(j) / output_rate_hz);
        Trial resampled = sample_at_times(t, times, output_rate_hz);
        resampled.labels = t.labels;
        resampled.id = t.id;
        t = std::move(resampled);
      }
      out.push_back({std::move(t), d, labels[k]});
    }
  }
  return out;
}

std::optional<std::array<double, 2>> GeneratorModel::hand_reach() const {
  const auto& rigid = generator_->rigid;
  if (!rigid || !rigid->hands_within_reach()) return std::nullopt;
  return std::array<double, 2>{static_cast<double>(rigid->reach_limit.data()[0]),
                               static_cast<double>(rigid->reach_limit.data()[1])};
}

SceneValues GeneratorModel::requested_scene(const ConditionLabels& labels) const {
  SceneValues v{};
  for (std::size_t i = 0; i < kSceneInputs; ++i) v[i] = schema_.scene_value(labels, i);
  return v;
}

double GeneratorModel::carry_distance_m(const ConditionLabels& labels) const {
  const auto& inputs = schema_.scene_inputs();
  if (inputs.size() < 2 || inputs[0].name != scene_input_names()[0] || inputs[1].name != scene_input_names()[1]) {
    return 0.0;
  }
  return std::hypot(schema_.scene_value(labels, 0), schema_.scene_value(labels, 1));
}

TensorF GeneratorModel::forward_chunk(const std::vector<ConditionLabels>& labels, const std::vector<uint64_t>& seeds,
                                      int64_t begin, int64_t count, double truncation,
                                      std::vector<double>& duration_normals) const {
  const int64_t zd = z_dim(), cd = schema_.dim();
  TensorF z = TensorF::empty({count, zd});
  TensorF y = cd > 0 ? TensorF::empty({count, cd}) : TensorF();
  duration_normals.assign(static_cast<std::size_t>(count), 0.0);
  for (int64_t i = 0; i < count; ++i) {
    const auto k = static_cast<std::size_t>(begin + i);
    Rng rng(seeds[k]);
    const std::vector<float> latent = draw_latent(rng, zd, truncation);
    std::copy(latent.begin(), latent.end(), z.data() + i * zd);
    duration_normals[static_cast<std::size_t>(i)] = standard_normal(rng);
    if (cd > 0) {
      const std::vector<float> c = schema_.encode(labels[k]);
      std::copy(c.begin(), c.end(), y.data() + i * cd);
    }
  }
  const BatchInvariantGemm served_arithmetic;  // motiond's arithmetic: generation here gives its bytes
  return generator_->forward(z, y);
}

void GeneratorModel::fit_rigid_output(const TensorF& x_normalised) {
  if (!generator_->rigid) throw std::logic_error("fit_rigid_output: the generator has no rigid output layer");
  generator_->rigid->fit(x_normalised, normalization);
}

void GeneratorModel::calibrate_duration_motion_term(uint64_t seed, int64_t per_cell) {
  DurationRegression term = durations.motion_term();
  if (!term.active()) return;
  if (per_cell < 1) throw std::invalid_argument("calibrate_duration_motion_term: per_cell must be >= 1");
  check_truncation(default_truncation, "generator.truncation");
  NoGradGuard no_grad;
  term.generated_offset_log.assign(static_cast<std::size_t>(schema_.cell_count()), 0.0);
  for (int64_t cell = 0; cell < schema_.cell_count(); ++cell) {
    // The motions generate(cell's labels, derive_seed(seed, cell), per_cell) would make.
    const std::vector<ConditionLabels> labels(static_cast<std::size_t>(per_cell), schema_.cell_labels(cell));
    std::vector<uint64_t> seeds;
    for (int64_t i = 0; i < per_cell; ++i) {
      seeds.push_back(derive_seed(derive_seed(seed, static_cast<uint64_t>(cell)), static_cast<uint64_t>(i)));
    }
    double sum = 0;
    for (int64_t begin = 0; begin < per_cell; begin += kGenerateChunk) {
      const int64_t b = std::min(kGenerateChunk, per_cell - begin);
      std::vector<double> unused_normals;
      const TensorF x = forward_chunk(labels, seeds, begin, b, default_truncation, unused_normals);
      const int64_t values = x.shape()[1] * x.shape()[2];
      if (values != kDurationMotionValues) throw std::logic_error("calibrate: the generator's motions are not 32 x 48");
      for (int64_t i = 0; i < b; ++i) sum += term.offset_log(x.data() + i * values);
    }
    term.generated_offset_log[static_cast<std::size_t>(cell)] = sum / static_cast<double>(per_cell);
  }
  durations.set_motion_term(std::move(term));
}

Checkpoint GeneratorModel::to_checkpoint() const {
  Checkpoint c;
  for (const auto& [name, t] : generator_->state()) c.tensors.emplace_back("generator." + name, t.clone());
  for (const auto& [name, t] : critic_->state()) c.tensors.emplace_back("critic." + name, t.clone());
  c.metadata["model.kind"] = "generator";
  c.metadata["generator.variant"] = to_string(variant_);
  c.metadata["generator.z_dim"] = std::to_string(z_dim());
  if (output_ != GeneratorOutput::kMarkers) c.metadata["generator.output"] = to_string(output_);
  c.metadata["generator.frames"] = std::to_string(kStudySequenceFrames);
  check_truncation(default_truncation, "generator.truncation");
  c.metadata["generator.truncation"] = metadata_number_text(default_truncation);
  if (bowl_end_warp) {
    if (schema_.scene_inputs().size() != kSceneInputs) {
      throw std::logic_error("generator.bowl_end_warp needs the scene inputs");
    }
    c.metadata["generator.bowl_end_warp"] = "on";
  }
  schema_.write_metadata(c.metadata);
  if (normalization.features() > 0) normalization.write_metadata(c.metadata);
  if (durations.fitted()) durations.write_metadata(c.metadata);
  for (const auto& [key, value] : provenance) c.metadata["provenance." + key] = value;
  return c;
}

GeneratorModel GeneratorModel::from_checkpoint(const Checkpoint& c, const std::string& source) {
  const auto kind = c.metadata.find("model.kind");
  if (kind == c.metadata.end()) throw CheckpointError("checkpoint '" + source + "': metadata 'model.kind' is missing");
  if (kind->second != "generator") {
    throw CheckpointError("checkpoint '" + source + "' holds a '" + kind->second + "' model, not a generator");
  }
  try {
    const GanVariant variant = parse_gan_variant(required_metadata(c.metadata, "generator.variant"));
    if (required_metadata(c.metadata, "generator.z_dim") != "100") {
      throw std::invalid_argument("generator.z_dim must be 100 (the reference generator)");
    }
    const auto output = c.metadata.find("generator.output");
    GeneratorModel model(
        ConditionSchema::from_metadata(c.metadata), variant, 0,
        output == c.metadata.end() ? GeneratorOutput::kMarkers : parse_generator_output(output->second));
    if (const auto t = c.metadata.find("generator.truncation"); t != c.metadata.end()) {
      model.default_truncation = parse_metadata_number(t->second, "generator.truncation");
      check_truncation(model.default_truncation, "generator.truncation");
    }
    if (const auto w = c.metadata.find("generator.bowl_end_warp"); w != c.metadata.end()) {
      if (w->second != "on" || model.schema_.scene_inputs().size() != kSceneInputs) {
        throw std::invalid_argument("generator.bowl_end_warp must be 'on', on a generator with scene inputs");
      }
      model.bowl_end_warp = true;
    }
    if (c.metadata.count("normalization.features")) {
      model.normalization = FeatureNormalization::from_metadata(c.metadata);
      if (model.normalization.features() != kFeatureCount) {
        throw std::invalid_argument("normalisation has " + std::to_string(model.normalization.features()) +
                                    " features, expected 48");
      }
    }
    if (c.metadata.count("duration.model")) {
      model.durations = DurationModel::from_metadata(c.metadata);
      if (model.durations.cell_count() != model.schema_.cell_count()) {
        throw std::invalid_argument("duration model has " + std::to_string(model.durations.cell_count()) +
                                    " cells, the schema " + std::to_string(model.schema_.cell_count()));
      }
    }
    for (const auto& [key, value] : c.metadata) {
      if (key.rfind("provenance.", 0) == 0) model.provenance[key.substr(11)] = value;
    }
    std::vector<std::pair<std::string, TensorF>> destinations;
    for (const auto& [name, t] : model.generator_->state()) destinations.emplace_back("generator." + name, t);
    for (const auto& [name, t] : model.critic_->state()) destinations.emplace_back("critic." + name, t);
    // A training checkpoint also carries the rest of the run's state (gan_resume_state.h).
    Checkpoint weights;
    for (const auto& entry : c.tensors) {
      if (entry.first.rfind("optimizer.", 0) != 0 && entry.first.rfind("resume.", 0) != 0) {
        weights.tensors.push_back(entry);
      }
    }
    assign_named_tensors(weights, destinations);
    return model;
  } catch (const CheckpointError& e) {
    throw CheckpointError("checkpoint '" + source + "': " + e.what());
  } catch (const std::exception& e) {
    throw CheckpointError("checkpoint '" + source + "': " + e.what());
  }
}

void GeneratorModel::save(const std::string& path) const { save_checkpoint(path, to_checkpoint()); }

GeneratorModel GeneratorModel::load(const std::string& path) { return from_checkpoint(load_checkpoint(path), path); }

void GeneratorModel::set_label_defaults(const ConditionSchema& schema) {
  bool same = schema.fields().size() == schema_.fields().size() && schema.scene_inputs() == schema_.scene_inputs();
  for (std::size_t i = 0; same && i < schema.fields().size(); ++i) {
    same =
        schema.fields()[i].name == schema_.fields()[i].name && schema.fields()[i].values == schema_.fields()[i].values;
  }
  if (!same) {
    throw std::invalid_argument("set_label_defaults: " + schema.describe() + " is not the model's schema " +
                                schema_.describe() + " but for its defaults");
  }
  schema_ = schema;
}

void GeneratorModel::load_weights(const GeneratorModel& other) {
  if (!(other.schema_ == schema_) || other.variant_ != variant_ || other.output_ != output_) {
    throw CheckpointError("cannot resume: the checkpoint is a " + to_string(other.variant_) + " model (output " +
                          to_string(other.output_) + ") with schema " + other.schema_.describe() + ", this run is " +
                          to_string(variant_) + " with " + schema_.describe() + " and output " + to_string(output_));
  }
  copy_state(*other.generator_, *generator_, "generator");
  copy_state(*other.critic_, *critic_, "critic");
}

}  // namespace motion
