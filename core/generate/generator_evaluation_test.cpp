// evaluate_generator on a small fixed split whose answers can be computed
// independently: the counts, the real motions' plausibility, the noise floor
// rule, the duration errors, memorisation against the training set and the
// scene errors of a generator with scene inputs; a recognizer of chosen
// condition fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/generate/generator_metrics.h"
#include "core/generate/scene_accuracy.h"
#include "core/random/random.h"
#include "tests/support/generator_fixtures.h"

namespace motion {
namespace {

struct Fixture {
  SynthesisCorpus corpus = prepare_synthesis_corpus(testing_support::labelled_synthetic_carries());
  SynthesisSplit split = split_synthesis_corpus(corpus, std::vector<std::string>{"P02"});
  GeneratorModel model = testing_support::untrained_scene_generator_model();
};

GeneratorEvaluationOptions small_options() {
  GeneratorEvaluationOptions o;
  o.count = 6;
  o.seed = 3;
  o.recognizer_seeds = 1;
  o.recognizer.epochs = 2;
  o.recognizer.augment_copies = 1;
  o.recognizer.validation_participants = 0;
  return o;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

TEST(GeneratorEvaluationTest, KnownAnswersOnASmallSplit) {
  const Fixture f;
  ASSERT_EQ(f.split.train.size(), 4u);  // P01
  ASSERT_EQ(f.split.test.size(), 2u);   // P02
  const GeneratorEvaluation e = evaluate_generator(f.model, f.split, small_options());
  EXPECT_EQ(e.train_trials, 4);
  EXPECT_EQ(e.test_trials, 2);
  EXPECT_EQ(e.generated.n, 6);
  EXPECT_EQ(e.real.n, 2);
  EXPECT_EQ(e.matched_n, 2);
  EXPECT_EQ(e.recognizers.size(), 1u);
  EXPECT_EQ(e.recognizer_classes.size(), 6u);
  // Fewer than 4 held-out motions: no noise floor between their halves.
  EXPECT_TRUE(std::isnan(e.real.fid_test));

  // The real motions' plausibility is that of their own 32 frames.
  std::vector<Trial> real;
  for (const SynthesisTrial* t : f.split.test) {
    real.push_back(from_feature_matrix(t->features, 31.0 / t->duration_s, t->id));
  }
  const PlausibilityStats p = plausibility(real);
  EXPECT_DOUBLE_EQ(e.real.plausibility.head_rigid_std_m, p.head_rigid_std_m);
  EXPECT_DOUBLE_EQ(e.real.plausibility.foot_sliding_mps, p.foot_sliding_mps);

  // Durations: the cell means' log-error on the held-out trials.
  double squared = 0;
  for (const SynthesisTrial* t : f.split.test) {
    const int64_t cell = f.model.schema().cell_index(f.model.schema().labels_of(t->labels));
    squared += std::pow(std::log(t->duration_s) - f.model.durations.mean_log(cell), 2);
  }
  EXPECT_NEAR(e.durations.rmse_log_cell_only, std::sqrt(squared / 2), 1e-12);

  // Memorisation: each held-out motion's nearest training motion, in normalised units.
  auto rows = [&](const std::vector<const SynthesisTrial*>& trials) {
    Eigen::MatrixXf m(static_cast<Eigen::Index>(trials.size()), 32 * 48);
    for (std::size_t i = 0; i < trials.size(); ++i) {
      const FeatureMatrix n = f.model.normalization.applied(trials[i]->features);
      m.row(static_cast<Eigen::Index>(i)) = Eigen::Map<const Eigen::RowVectorXf>(n.data(), n.size());
    }
    return m;
  };
  EXPECT_NEAR(e.memorisation.real_median, median(nearest_neighbour_distances(rows(f.split.test), rows(f.split.train))),
              1e-9);
  EXPECT_EQ(e.memorisation.generated, 6);

  // The scene: the generated set against the training scenes it asked for, and one motion per held-out trial.
  EXPECT_EQ(e.scene_train.n, 6);
  const SceneErrorStats held_out = scene_errors(f.model, f.split.test, derive_seed(3, 11));
  EXPECT_EQ(e.scene_held_out.n, 2);
  EXPECT_DOUBLE_EQ(e.scene_held_out.end_error_median_m, held_out.end_error_median_m);
  EXPECT_DOUBLE_EQ(e.scene_held_out.end_error_p95_m, held_out.end_error_p95_m);
}

TEST(GeneratorEvaluationTest, AGeneratorWithoutSceneInputsHasNoSceneFigures) {
  const Fixture f;
  const GeneratorEvaluation e =
      evaluate_generator(testing_support::untrained_generator_model(), f.split, small_options());
  EXPECT_EQ(e.scene_train.n, 0);
  EXPECT_EQ(e.scene_held_out.n, 0);
  EXPECT_THROW(evaluate_generator(f.model, f.split,
                                  [] {
                                    GeneratorEvaluationOptions o = small_options();
                                    o.count = 1;
                                    return o;
                                  }()),
               std::invalid_argument);
}

TEST(GeneratorEvaluationTest, TheRecognizerTellsApartTheFieldsItIsGiven) {
  const Fixture f;
  GeneratorEvaluationOptions o = small_options();
  o.recognizer_fields = {"balance"};
  const GeneratorEvaluation e = evaluate_generator(f.model, f.split, o);
  EXPECT_EQ(e.recognizer_classes, (std::vector<std::string>{"balanced", "unbalanced"}));
  EXPECT_EQ(e.generated.field_accuracy.count("balance"), 1u);
  EXPECT_EQ(e.generated.field_accuracy.count("weight"), 0u);
  EXPECT_EQ(e.real_train_field_accuracy.count("weight"), 0u);
  o.recognizer_fields = {"size"};  // not a field of the model's condition
  EXPECT_THROW(evaluate_generator(f.model, f.split, o), std::invalid_argument);
}

}  // namespace
}  // namespace motion
