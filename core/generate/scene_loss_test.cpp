// The scene losses on motions whose answers are known, undone from the
// z-scoring, and their gradients pulling the bowl's end toward the request
// and its first and last heights toward the requested tables.
#include "core/generate/scene_loss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/autograd/engine.h"
#include "core/generate/scene_condition.h"
#include "core/mocap/preprocessing/sampling.h"

namespace motion {
namespace {

ConditionSchema schema() {
  return ConditionSchema({}, {{"bowl_end_x_m", -2, 2, 1},
                              {"bowl_end_y_m", -2, 2, 0},
                              {"start_table_height_m", 0.5, 1.0, 0.75},
                              {"end_table_height_m", 0.5, 1.0, 0.75}});
}

// Two frames facing +y (waist markers 0.1 m to either side), the bowl from (2, 3) to (3, 3): 1 m to the right.
FeatureMatrix motion_in_metres() {
  FeatureMatrix f = FeatureMatrix::Zero(2, 48);
  for (int frame = 0; frame < 2; ++frame) {
    for (int m : {7, 9}) f(frame, 3 * m) = -0.1f;  // LASI LPSI at -x: the left of a person facing +y
    for (int m : {8, 10}) f(frame, 3 * m) = 0.1f;
    f(frame, 45) = frame == 0 ? 2.0f : 3.0f;
    f(frame, 46) = 3.0f;
  }
  return f;
}

TEST(SceneLossTest, IsTheSquaredDistanceToTheRequestedEndInMetres) {
  std::vector<double> mean(48, 0.5), std(48, 2.0);
  const FeatureNormalization n(mean, std);
  const FeatureMatrix normalised = n.applied(motion_in_metres());
  TensorF motions = TensorF::from_vector({1, 2, 48}, std::vector<float>(normalised.data(), normalised.data() + 96));
  motions.set_requires_grad(true);
  const ConditionSchema s = schema();
  // Asked: 0.5 ahead, 0 left (encoded 0.25, 0); measured: 0 ahead, -1 left -> 0.25 + 1.
  std::vector<float> y = s.encode({{"bowl_end_x_m", "0.5"}, {"bowl_end_y_m", "0"}});
  const TensorF conditions = TensorF::from_vector({1, 4}, y);
  const TensorF loss = scene_end_loss(motions, conditions, s, n);
  EXPECT_NEAR(loss.item(), 1.25, 1e-5);
  backward(loss);
  // d/d(bowl end y, normalised) = 2 (e_left - r_left) * d(left)/d(y_end) * std: the person's left is -x,
  // so raising y moves the end forward: 2 * (0 - 0.5) * 1 * 2 = -2 on y; on x: 2 * (-1 - 0) * (-1) * 2 = 4.
  const float* g = motions.grad().data();
  EXPECT_NEAR(g[48 + 45], 4.0, 1e-4);
  EXPECT_NEAR(g[48 + 46], -2.0, 1e-4);
  EXPECT_THROW(scene_end_loss(motions, conditions, ConditionSchema::study(), n), std::invalid_argument);
}

TEST(SceneHeightLossTest, IsTheSquaredHeightErrorOfTheBowlOnItsTablesForItsSize) {
  std::vector<double> mean(48, 0.5), std(48, 2.0);
  const FeatureNormalization n(mean, std);
  const ConditionSchema s({{"size", {"S", "M", "L", "XL"}, ""}}, schema().scene_inputs());
  // A size L bowl: its marker 1 cm too high on the start table (0.8 m) and 5 cm too low on the end table (0.9 m).
  const double above = bowl_marker_above_table_m("L");
  FeatureMatrix f = motion_in_metres();
  f(0, 47) = static_cast<float>(0.8 + above + 0.01);
  f(1, 47) = static_cast<float>(0.9 + above - 0.05);
  const FeatureMatrix normalised = n.applied(f);
  TensorF motions = TensorF::from_vector({1, 2, 48}, std::vector<float>(normalised.data(), normalised.data() + 96));
  motions.set_requires_grad(true);
  const TensorF conditions = TensorF::from_vector(
      {1, s.dim()}, s.encode({{"size", "L"}, {"start_table_height_m", "0.8"}, {"end_table_height_m", "0.9"}}));
  const TensorF loss = scene_height_loss(motions, conditions, s, n);
  EXPECT_NEAR(loss.item(), 0.01 * 0.01 + 0.05 * 0.05, 1e-6);
  backward(loss);
  // d/d(z, normalised) = 2 e * std: 2 * 0.01 * 2 on the first frame, 2 * (-0.05) * 2 on the last.
  const float* g = motions.grad().data();
  EXPECT_NEAR(g[47], 0.04, 1e-4);
  EXPECT_NEAR(g[48 + 47], -0.2, 1e-4);
  EXPECT_NEAR(g[45], 0.0, 1e-7);
  // Another size moves the marker's height above the table, so the same motion is off by the difference.
  const TensorF small = TensorF::from_vector(
      {1, s.dim()}, s.encode({{"size", "S"}, {"start_table_height_m", "0.8"}, {"end_table_height_m", "0.9"}}));
  const double d = above - bowl_marker_above_table_m("S");
  EXPECT_NEAR(scene_height_loss(motions, small, s, n).item(), std::pow(0.01 + d, 2) + std::pow(d - 0.05, 2), 1e-5);
  // Without the size the heights cannot be read, nor without the scene inputs.
  const TensorF unsized = TensorF::from_vector({1, 4}, schema().encode({}));
  EXPECT_THROW(scene_height_loss(motions, unsized, schema(), n), std::invalid_argument);
  EXPECT_THROW(scene_height_loss(motions, conditions, ConditionSchema::study(), n), std::invalid_argument);
}

}  // namespace
}  // namespace motion
