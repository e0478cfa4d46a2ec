// The scene as a generator condition: measured on a motion in the person's
// start frame, encoded as continuous inputs with a trained range, carried in
// checkpoints (old ones without it load as before), and a duration that grows
// with the carry distance.
#include "core/generate/scene_condition.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/generate/condition_schema.h"
#include "core/generate/duration_distance.h"
#include "core/generate/generator_model.h"
#include "core/generate/wgan_trainer.h"
#include "core/sim/corpus.h"
#include "tests/support/error_of.h"
#include "tests/support/generator_fixtures.h"

namespace motion {
namespace {

using ::testing::HasSubstr;

using testing_support::error_of;

// Two frames: the pelvis faces `heading` (waist markers 0.1 m to either side),
// the BOWL marker moves from `from` to `to`.
FeatureMatrix two_frames(double heading, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  FeatureMatrix f = FeatureMatrix::Zero(2, 48);
  const Eigen::Vector2d left(-std::sin(heading), std::cos(heading));
  for (int frame = 0; frame < 2; ++frame) {
    for (int m : {7, 9}) f.block(frame, 3 * m, 1, 2) = (0.1 * left).cast<float>().transpose();    // LASI LPSI
    for (int m : {8, 10}) f.block(frame, 3 * m, 1, 2) = (-0.1 * left).cast<float>().transpose();  // RASI RPSI
    const Eigen::Vector3d b = frame == 0 ? from : to;
    f.block(frame, 45, 1, 3) = b.cast<float>().transpose();
  }
  return f;
}

TEST(SceneConditionTest, TheEndIsMeasuredInThePersonsStartFrame) {
  // Facing +y: a bowl moving 1 m along +x goes to the person's right.
  const FeatureMatrix f = two_frames(0.5 * std::numbers::pi, {2, 3, 0.9}, {3, 3, 0.7});
  EXPECT_NEAR(pelvis_heading(f, 0), 0.5 * std::numbers::pi, 1e-6);
  const SceneValues v = measure_scene(f, 0.1);
  EXPECT_NEAR(v[0], 0.0, 1e-6);   // forward
  EXPECT_NEAR(v[1], -1.0, 1e-6);  // left
  EXPECT_NEAR(v[2], 0.8, 1e-6);
  EXPECT_NEAR(v[3], 0.6, 1e-6);
  EXPECT_NEAR(scene_distance_m(v), 1.0, 1e-6);
  // Facing -x: the same carry is 1 m backwards.
  const SceneValues back = measure_scene(two_frames(std::numbers::pi, {2, 3, 0.9}, {3, 3, 0.7}), 0.1);
  EXPECT_NEAR(back[0], -1.0, 1e-6);
  EXPECT_NEAR(back[1], 0.0, 1e-6);
  EXPECT_NEAR(bowl_marker_above_table_m("M"), 0.095, 1e-12);
}

ConditionSchema scene_schema() {
  return ConditionSchema(ConditionSchema::study().fields(), {{"bowl_end_x_m", -2, 2, 1},
                                                             {"bowl_end_y_m", -2, 2, 0},
                                                             {"start_table_height_m", 0.5, 1.0, 0.75},
                                                             {"end_table_height_m", 0.5, 1.0, 0.75}});
}

TEST(SceneConditionTest, SceneInputsAreContinuousAfterTheOneHotBlocks) {
  const ConditionSchema s = scene_schema();
  EXPECT_EQ(s.dim(), 9);
  EXPECT_EQ(s.cell_count(), 6);  // the scene is not part of the cells
  const ConditionLabels labels = {{"weight", "heavier"},
                                  {"balance", "unbalanced"},
                                  {"bowl_end_x_m", "2"},
                                  {"bowl_end_y_m", "-2"},
                                  {"start_table_height_m", "0.75"}};
  const std::vector<float> y = s.encode(labels);
  const std::vector<float> expected = {0, 1, 0, 0, 1, 1, -1, 0, 0};  // end height: its default, 0.75
  ASSERT_EQ(y.size(), expected.size());
  for (std::size_t i = 0; i < y.size(); ++i) EXPECT_FLOAT_EQ(y[i], expected[i]) << i;
  EXPECT_EQ(s.cell_index(labels), s.cell_index({{"weight", "heavier"}, {"balance", "unbalanced"}}));
  EXPECT_THAT(error_of([&] {
                s.check_scene_ranges({{"bowl_end_y_m", "2.5"}});
              }),
              HasSubstr("bowl_end_y_m = 2.5 is outside the trained range [-2, 2]"));
  EXPECT_NO_THROW(s.check_scene_ranges(labels));
  EXPECT_THAT(error_of([&] {
                s.encode({{"weight", "heavy"}, {"balance", "balanced"}, {"bowl_end_x_m", "far"}});
              }),
              HasSubstr("bowl_end_x_m='far' is not a finite number"));
  EXPECT_THAT(error_of([] {
                ConditionSchema(ConditionSchema::study().fields(), {{"weight", 0, 1, 0}});
              }),
              HasSubstr("taken"));
  EXPECT_THROW(ConditionSchema({}, {{"a", 1, 1, 1}}), std::invalid_argument);
}

TEST(SceneConditionTest, SchemaRoundTripsAndOldMetadataHasNoSceneInputs) {
  std::map<std::string, std::string> meta;
  scene_schema().write_metadata(meta);
  EXPECT_EQ(meta.at("condition.scene.bowl_end_x_m"), "-2,2,1");
  EXPECT_EQ(ConditionSchema::from_metadata(meta), scene_schema());
  std::map<std::string, std::string> old;
  ConditionSchema::study().write_metadata(old);
  EXPECT_EQ(old.count("condition.scene"), 0u);
  EXPECT_TRUE(ConditionSchema::from_metadata(old).scene_inputs().empty());
  EXPECT_EQ(ConditionSchema::from_metadata(old).dim(), 5);
  meta["condition.scene.bowl_end_y_m"] = "-2,2";
  EXPECT_THAT(error_of([&] { ConditionSchema::from_metadata(meta); }), HasSubstr("condition.scene.bowl_end_y_m"));
}

TEST(SceneConditionTest, DistanceTermFitsTheSlopeOfLogDurationOnLogDistance) {
  std::vector<double> residuals, distances;
  for (int i = 0; i < 40; ++i) {
    const double d = 0.4 + 0.065 * i;
    distances.push_back(d);
    residuals.push_back(0.6 * std::log(d) + (i % 2 ? 0.01 : -0.01));
  }
  const DurationDistanceTerm t = fit_duration_distance(residuals, distances);
  EXPECT_NEAR(t.slope, 0.6, 0.01);
  EXPECT_NEAR(t.residual_std_log, 0.01, 0.002);
  EXPECT_NEAR(t.offset_log(3.0) - t.offset_log(0.5), 0.6 * std::log(6.0), 0.02);
  EXPECT_THROW(fit_duration_distance({0, 0, 0}, {1, 1, 1}), std::invalid_argument);
  EXPECT_DOUBLE_EQ(DurationDistanceTerm{}.offset_log(3.0), 0.0);
}

TEST(SceneConditionTest, AThreeMetreCarryLastsLongerThanAHalfMetreOne) {
  const GeneratorModel model = testing_support::untrained_scene_generator_model();
  auto request = [](const char* x) {
    return ConditionLabels{{"weight", "heavy"}, {"balance", "balanced"}, {"bowl_end_x_m", x}, {"bowl_end_y_m", "0"}};
  };
  const auto near = model.generate(request("0.5"), 7, 20), far = model.generate(request("3"), 7, 20);
  for (std::size_t i = 0; i < near.size(); ++i) {
    // Same seed, same normal: exp(0.5 log 6) = 2.45 times as long (unless clamped to the observed range).
    EXPECT_GT(far[i].duration_s, near[i].duration_s);
  }
  EXPECT_THAT(error_of([&] { model.generate(request("3.5"), 7, 1); }),
              HasSubstr("bowl_end_x_m = 3.5 is outside the trained range [-3, 3]"));
  // The checkpoint keeps the scene inputs and the distance term.
  const GeneratorModel loaded = GeneratorModel::from_checkpoint(model.to_checkpoint(), "test");
  EXPECT_EQ(loaded.schema(), model.schema());
  EXPECT_EQ(loaded.durations, model.durations);
  EXPECT_EQ(loaded.generate(request("3"), 7, 1)[0].duration_s, far[0].duration_s);
}

// With the bowl-end warp on, an (untrained) generator's bowl ends where it
// is asked; the setting survives a checkpoint, and a model without scene
// inputs cannot carry it.
TEST(SceneConditionTest, TheBowlEndWarpPutsTheBowlWhereItIsAsked) {
  GeneratorModel model = testing_support::untrained_scene_generator_model();
  const ConditionLabels request{
      {"weight", "heavy"}, {"balance", "balanced"}, {"bowl_end_x_m", "1.25"}, {"bowl_end_y_m", "-0.5"}};
  const SceneValues unwarped = measure_scene(to_feature_matrix(model.generate(request, 3, 1)[0].trial), 0);
  EXPECT_GT(std::hypot(unwarped[0] - 1.25, unwarped[1] + 0.5), 0.05);
  model.bowl_end_warp = true;
  const GeneratorModel loaded = GeneratorModel::from_checkpoint(model.to_checkpoint(), "test");
  EXPECT_TRUE(loaded.bowl_end_warp);
  for (const GeneratedMotion& g : loaded.generate(request, 3, 4)) {
    const SceneValues v = measure_scene(to_feature_matrix(g.trial), 0);
    EXPECT_NEAR(v[0], 1.25, 1e-4);
    EXPECT_NEAR(v[1], -0.5, 1e-4);
  }
  Checkpoint plain = testing_support::untrained_generator_model().to_checkpoint();
  plain.metadata["generator.bowl_end_warp"] = "on";
  EXPECT_THAT(error_of([&] { GeneratorModel::from_checkpoint(plain, "x.ckpt"); }), HasSubstr("bowl_end_warp"));
  GeneratorModel study = testing_support::untrained_generator_model();
  study.bowl_end_warp = true;
  EXPECT_THROW(study.to_checkpoint(), std::logic_error);
}

TEST(SceneConditionTest, FittedOnVariedScenesTheDurationGrowsWithTheDistance) {
  sim::SimulatorConfig config;
  config.participants = 1;
  config.scenes.mode = sim::SceneMode::kVaried;
  std::vector<Trial> trials;
  for (auto& t : sim::simulate_corpus(config)) trials.push_back(std::move(t.trial));
  const SynthesisCorpus corpus = prepare_synthesis_corpus(trials);
  std::vector<const SynthesisTrial*> train;
  for (const auto& t : corpus.trials) train.push_back(&t);
  const ConditionSchema schema = with_scene_inputs(ConditionSchema::study(), train);
  ASSERT_EQ(schema.scene_inputs().size(), 4u);
  EXPECT_LT(schema.scene_inputs()[0].lo, -2.0);
  EXPECT_GT(schema.scene_inputs()[0].hi, 2.0);
  EXPECT_GT(schema.scene_inputs()[2].lo, 0.5);
  EXPECT_LT(schema.scene_inputs()[2].hi, 1.1);
  const DurationModel d = fit_duration_model(train, schema);
  ASSERT_TRUE(d.distance_term().fitted);
  EXPECT_GT(d.distance_term().slope, 0.1);
  EXPECT_GT(d.predicted_log(0, nullptr, 3.0), d.predicted_log(0, nullptr, 0.5) + 0.2);
  // Each training sample's condition holds the scene its own motion shows.
  const ConditionLabels c = synthesis_condition(schema, train[0]->labels, train[0]->features);
  EXPECT_EQ(c.size(), 6u);
  const SceneValues v = measure_scene(train[0]->features, bowl_marker_above_table_m(train[0]->labels.size));
  EXPECT_DOUBLE_EQ(schema.scene_value(c, 0), v[0]);
}

}  // namespace
}  // namespace motion
