#include "core/generate/synthesis_corpus.h"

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

ConditionLabels synthesis_condition(const ConditionSchema& schema, const TrialLabels& labels,
                                    const FeatureMatrix& features) {
  ConditionLabels out = schema.labels_of(labels);
  if (schema.scene_inputs().empty()) return out;
  const SceneValues scene = measure_scene(features, bowl_marker_above_table_m(labels.size));
  for (std::size_t i = 0; i < schema.scene_inputs().size(); ++i) {
    const auto at = std::find(scene_input_names().begin(), scene_input_names().end(), schema.scene_inputs()[i].name);
    if (at == scene_input_names().end()) {
      throw std::invalid_argument("unknown scene input '" + schema.scene_inputs()[i].name + "'");
    }
    out[*at] = scene_value_text(scene[static_cast<std::size_t>(at - scene_input_names().begin())]);
  }
  return out;
}

namespace {

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool study_layout(const SceneValues& v) {
  const double d = scene_distance_m(v);
  return std::abs(v[2] - 0.75) < 0.01 && std::abs(v[3] - 0.75) < 0.01 && d > 0.8 && d < 1.2;
}

}  // namespace

ConditionSchema with_scene_inputs(const ConditionSchema& base, const std::vector<const SynthesisTrial*>& train) {
  if (train.empty()) throw std::invalid_argument("with_scene_inputs: no training trials");
  std::vector<SceneValues> all, study;
  for (const SynthesisTrial* t : train) {
    all.push_back(measure_scene(t->features, bowl_marker_above_table_m(t->labels.size)));
    if (study_layout(all.back())) study.push_back(all.back());
  }
  const std::vector<SceneValues>& reference = study.empty() ? all : study;
  std::vector<SceneInput> inputs;
  for (std::size_t i = 0; i < kSceneInputs; ++i) {
    std::vector<double> values, defaults;
    for (const SceneValues& v : all) values.push_back(v[i]);
    for (const SceneValues& v : reference) defaults.push_back(v[i]);
    std::sort(values.begin(), values.end());
    const auto quantile = [&values](double q) {
      return values[static_cast<std::size_t>(std::lround(q * static_cast<double>(values.size() - 1)))];
    };
    const double lo = quantile(0.005), spread = std::max(quantile(0.995) - lo, 1e-3);  // a constant one gets a range
    inputs.push_back({scene_input_names()[i], lo, lo + spread, median_of(defaults)});
  }
  return ConditionSchema(base.fields(), std::move(inputs));
}

const std::vector<std::string>& default_label_fields() {
  static const std::vector<std::string> fields = {"size"};
  return fields;
}

ConditionSchema with_label_defaults(const ConditionSchema& base, const std::vector<const SynthesisTrial*>& train) {
  if (train.empty()) throw std::invalid_argument("with_label_defaults: no training trials");
  std::vector<ConditionField> fields = base.fields();
  for (ConditionField& f : fields) {
    const auto& defaulted = default_label_fields();
    if (std::find(defaulted.begin(), defaulted.end(), f.name) == defaulted.end()) continue;
    std::vector<int64_t> counts(f.values.size(), 0);
    for (const SynthesisTrial* t : train) {
      const auto v = std::find(f.values.begin(), f.values.end(), trial_label(t->labels, f.name));
      if (v != f.values.end()) ++counts[static_cast<std::size_t>(v - f.values.begin())];
    }
    f.default_value =
        f.values[static_cast<std::size_t>(std::max_element(counts.begin(), counts.end()) - counts.begin())];
  }
  return ConditionSchema(std::move(fields), base.scene_inputs());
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
      conditions.push_back(schema.encode(synthesis_condition(schema, t.labels, features.back())));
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
  if (!schema.scene_inputs().empty()) {
    std::vector<double> residuals, distances;
    for (std::size_t i = 0; i < trials.size(); ++i) {
      residuals.push_back(std::log(durations[i]) - model.mean_log(cells[i]));
      distances.push_back(
          scene_distance_m(measure_scene(trials[i]->features, bowl_marker_above_table_m(trials[i]->labels.size))));
    }
    model.set_distance_term(fit_duration_distance(residuals, distances));
    // The motion term learns what the distance leaves.
    for (std::size_t i = 0; i < trials.size(); ++i) {
      durations[i] *= std::exp(-model.distance_term().offset_log(distances[i]));
    }
  }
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

}  // namespace motion
