// A Generate request's scene: the end turned into the person's start frame,
// each value checked against the generator's trained range, and motions
// placed so that the person faces where the request says.
#include "server/scene_placement.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/generate/scene_condition.h"
#include "server/generator_backend.h"
#include "server/request_error.h"
#include "tests/support/generator_fixtures.h"

namespace motion::server {
namespace {

using ::testing::HasSubstr;

std::vector<SceneInput> inputs() { return testing_support::untrained_scene_generator_model().schema().scene_inputs(); }

v1::Placement placement(double end_x, double end_y) {
  v1::Placement p;
  p.set_bowl_start_x_m(1.0);
  p.set_bowl_start_y_m(-2.0);
  p.set_facing_rad(std::numbers::pi / 2);  // facing +y
  p.set_bowl_end_x_m(end_x);
  p.set_bowl_end_y_m(end_y);
  return p;
}

// The RequestError of f, or a code of OK.
std::pair<grpc::StatusCode, std::string> error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const RequestError& e) {
    return {e.code(), e.what()};
  }
  return {grpc::StatusCode::OK, ""};
}

TEST(ScenePlacementTest, TheEndIsAskedForInThePersonsStartFrame) {
  // Facing +y from (1, -2): (0, -2) is 1 m to the left and 0 ahead; (1, 0) 2 m ahead.
  auto labels = scene_labels(placement(0.0, -2.0), inputs(), "g", 10);
  EXPECT_NEAR(std::stod(labels.at("bowl_end_x_m")), 0.0, 1e-12);
  EXPECT_NEAR(std::stod(labels.at("bowl_end_y_m")), 1.0, 1e-12);
  EXPECT_EQ(labels.count("start_table_height_m"), 0u);
  labels = scene_labels(placement(1.0, 0.0), inputs(), "g", 10);
  EXPECT_NEAR(std::stod(labels.at("bowl_end_x_m")), 2.0, 1e-12);
  v1::Placement heights;
  heights.set_end_table_height_m(0.9);
  EXPECT_EQ(scene_labels(heights, inputs(), "g", 10).at("end_table_height_m"), "0.9");
  EXPECT_TRUE(scene_labels(v1::Placement{}, {}, "g", 10).empty());
}

TEST(ScenePlacementTest, ValuesOutsideTheTrainedRangeAndGeneratorsWithoutSceneInputsAreRefused) {
  const auto far = error_of([] { scene_labels(placement(1.0, 2.0), inputs(), "generator-cond", 10); });
  EXPECT_EQ(far.first, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(far.second, HasSubstr("placement.bowl_end_x_m"));
  EXPECT_THAT(far.second, HasSubstr("4 m is outside generator generator-cond's trained range [-3, 3] m"));
  v1::Placement high;
  high.set_start_table_height_m(1.2);
  const auto tall = error_of([&] { scene_labels(high, inputs(), "g", 10); });
  EXPECT_EQ(tall.first, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(tall.second, HasSubstr("placement.start_table_height_m: the table height 1.2 m is outside"));
  EXPECT_THAT(tall.second, HasSubstr("[0.55, 1.05] m"));
  v1::Placement half;
  half.set_bowl_end_x_m(1.0);
  EXPECT_THAT(error_of([&] { scene_labels(half, inputs(), "g", 10); }).second, HasSubstr("go together"));
  v1::Placement nan = placement(1.0, 0.0);
  nan.set_bowl_end_y_m(std::nan(""));
  EXPECT_THAT(error_of([&] { scene_labels(nan, inputs(), "g", 10); }).second,
              HasSubstr("placement.bowl_end_y_m: must be finite"));
  EXPECT_EQ(error_of([] { scene_labels(placement(1.0, 0.0), inputs(), "g", 0.5); }).first,
            grpc::StatusCode::INVALID_ARGUMENT);
  const auto none = error_of([] { scene_labels(placement(1.0, 0.0), {}, "generator-cond", 10); });
  EXPECT_EQ(none.first, grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(none.second, HasSubstr("generator generator-cond has no scene inputs"));
}

TEST(ScenePlacementTest, PlacedMotionsFaceTheRequestedHeadingAndFartherCarriesLastLonger) {
  const auto model = std::make_shared<const GeneratorModel>(testing_support::untrained_scene_generator_model());
  const auto backend = make_generator_backend("generator-cond", 1, model);
  ASSERT_EQ(backend->scene_inputs().size(), 4u);
  GenerationRequest r;
  r.labels = {{"weight", "heavy"}, {"balance", "balanced"}};
  r.seed = 3;
  r.count = 2;
  r.place = true;
  r.bowl_start_x_m = 1.0;
  r.bowl_start_y_m = -2.0;
  r.facing_rad = 0.7;
  r.face_heading = true;
  r.scene = {{"bowl_end_x_m", "0.5"}, {"bowl_end_y_m", "0"}};
  const auto near = backend->generate(r);
  r.scene = {{"bowl_end_x_m", "3"}, {"bowl_end_y_m", "0"}};
  const auto far = backend->generate(r);
  for (std::size_t i = 0; i < near.size(); ++i) {
    EXPECT_NEAR(pelvis_heading(near[i].trial, 0), 0.7, 1e-5);
    const int64_t bowl = near[i].trial.marker_index("BOWL");
    EXPECT_NEAR(near[i].trial.at(0, bowl, 0), 1.0, 1e-6);
    EXPECT_NEAR(near[i].trial.at(0, bowl, 1), -2.0, 1e-6);
    EXPECT_GT(far[i].duration_s, near[i].duration_s);
  }
}

}  // namespace
}  // namespace motion::server
