// The scene loss on a motion whose answer is known, undone from the
// z-scoring, and its gradient pulling the bowl's end toward the request.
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

}  // namespace
}  // namespace motion
