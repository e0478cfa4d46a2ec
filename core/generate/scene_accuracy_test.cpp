// The scene errors on fixed inputs with known answers, and through a
// generator with scene inputs.
#include "core/generate/scene_accuracy.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/eval/quantile.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "tests/support/generator_fixtures.h"

namespace motion {
namespace {

TEST(SceneAccuracyTest, EndErrorIsTheHorizontalDistanceToTheRequestedEnd) {
  // Three requests and what came out: end errors 0.05 (3-4-5), 0 and 1; heights off by 0.02 / 0.1.
  const std::vector<SceneValues> requested = {{1, 0, 0.75, 0.75}, {2, 2, 0.6, 1.0}, {0, -1, 0.8, 0.8}};
  const std::vector<SceneValues> measured = {{1.03, 0.04, 0.77, 0.65}, {2, 2, 0.6, 1.0}, {0, 0, 0.8, 0.8}};
  const SceneErrorStats s = scene_error_stats(requested, measured);
  EXPECT_EQ(s.n, 3);
  EXPECT_NEAR(s.end_error_median_m, 0.05, 1e-12);
  EXPECT_NEAR(s.end_error_p95_m, 0.05 + 0.9 * 0.95, 1e-12);  // between 0.05 and 1 at 1.9 of 2
  EXPECT_NEAR(s.end_error_mean_m, 1.05 / 3, 1e-12);
  EXPECT_NEAR(s.start_height_error_median_m, 0.0, 1e-12);
  EXPECT_NEAR(s.end_height_error_median_m, 0.0, 1e-12);
  EXPECT_NEAR(s.requested_distance_median_m, 1.0, 1e-12);
  EXPECT_THROW(scene_error_stats(requested, {}), std::invalid_argument);
}

TEST(SceneAccuracyTest, GeneratedMotionsAreMeasuredAgainstTheTrialsScenes) {
  const GeneratorModel model = testing_support::untrained_scene_generator_model();
  const SynthesisCorpus corpus = prepare_synthesis_corpus(testing_support::labelled_synthetic_carries());
  std::vector<const SynthesisTrial*> trials;
  for (const auto& t : corpus.trials) trials.push_back(&t);
  const SceneErrorStats s = scene_errors(model, trials, 1);
  EXPECT_EQ(s.n, static_cast<int64_t>(trials.size()));
  EXPECT_TRUE(std::isfinite(s.end_error_median_m));
  EXPECT_GE(s.end_error_p95_m, s.end_error_median_m);
  // The requests are the trials' own scenes.
  std::vector<double> distances;
  for (const SynthesisTrial* t : trials) {
    distances.push_back(scene_distance_m(measure_scene(t->features, bowl_marker_above_table_m(t->labels.size))));
  }
  EXPECT_NEAR(s.requested_distance_median_m, quantile(distances, 0.5), 1e-12);
  EXPECT_GT(s.requested_distance_median_m, 1.0);
  EXPECT_THROW(scene_errors(testing_support::untrained_generator_model(), trials, 1), std::invalid_argument);
}

}  // namespace
}  // namespace motion
