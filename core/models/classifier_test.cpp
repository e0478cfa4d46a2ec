// The classifier's bowl branch (the generator evaluation's recognizer): it
// adds branches.3 over LHND RHND BOWL and makes the output depend on the
// bowl marker, which the reference network never reads.
#include "core/models/classifier.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/autograd/grad_mode.h"
#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

TensorF with_bowl_moved(const TensorF& x, float by) {
  TensorF y = x.clone();
  for (int64_t r = 0; r < y.numel() / kFeatureCount; ++r) y.data()[r * kFeatureCount + 45] += by;
  return y;
}

float largest_difference(const TensorF& a, const TensorF& b) {
  float d = 0;
  for (int64_t i = 0; i < a.numel(); ++i) d = std::max(d, std::abs(a.data()[i] - b.data()[i]));
  return d;
}

TEST(ClassifierTest, OnlyTheBowlBranchReadsTheBowl) {
  NoGradGuard no_grad;
  std::mt19937_64 data_rng(1);
  TensorF x = TensorF::empty({2, 32, kFeatureCount});
  std::normal_distribution<float> normal;
  for (int64_t i = 0; i < x.numel(); ++i) x.data()[i] = normal(data_rng);
  Rng rng(3), rng_bowl(3);
  Classifier<float> reference(6, rng);
  Classifier<float> recognizer(6, rng_bowl, 0.5f, /*bowl_branch=*/true);
  reference.set_training(false);
  recognizer.set_training(false);
  EXPECT_EQ(reference.branches.size(), 3u);
  ASSERT_EQ(recognizer.branches.size(), 4u);
  EXPECT_EQ(recognizer.features(x).shape(), (Shape{2, 128}));
  bool named = false;
  for (const auto& [name, t] : recognizer.named_parameters()) named = named || name == "branches.3.c1.weight";
  EXPECT_TRUE(named);
  const TensorF moved = with_bowl_moved(x, 2.0f);
  EXPECT_EQ(largest_difference(reference.forward(x), reference.forward(moved)), 0.0f);
  EXPECT_GT(largest_difference(recognizer.forward(x), recognizer.forward(moved)), 1e-4f);
}

}  // namespace
}  // namespace motion
