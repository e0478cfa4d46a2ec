// Shape ops: values and first/second-order finite-difference checks.
#include "core/ops/shape_ops.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::random_uniform;
using test::to_vector;
using Inputs = std::vector<TensorD>;

TEST(ShapeOpsTest, TransposeSliceSelectConcatValues) {
  const TensorD x = TensorD::from_vector({2, 3}, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(to_vector(transpose(x, 0, 1)), (std::vector<double>{1, 4, 2, 5, 3, 6}));
  EXPECT_EQ(to_vector(slice(x, 1, 1, 2)), (std::vector<double>{2, 3, 5, 6}));
  EXPECT_EQ(to_vector(index_select(x, 1, {2, 0})), (std::vector<double>{3, 1, 6, 4}));
  EXPECT_EQ(to_vector(concat<double>({x, x}, 0)), (std::vector<double>{1, 2, 3, 4, 5, 6, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(reshape(x, {3, -1}).shape(), (Shape{3, 2}));
}

TEST(ShapeOpsTest, TransposeInferencePathMatchesTheRecordedPath) {
  std::mt19937_64 rng(54);
  const TensorD x = random_uniform({2, 3, 4}, rng);
  TensorD leaf = x.clone();
  leaf.set_requires_grad(true);
  EXPECT_EQ(to_vector(transpose(x, 0, 2)), to_vector(transpose(leaf, 0, 2)));
  EXPECT_EQ(transpose(x, 0, 2).shape(), (Shape{4, 3, 2}));
  // The last two dimensions (their own inference loop), either way round, rank 2 to 4.
  for (const Shape& shape : {Shape{3, 5}, Shape{2, 3, 5}, Shape{2, 1, 3, 5}}) {
    const TensorD a = random_uniform(shape, rng);
    TensorD recorded = a.clone();
    recorded.set_requires_grad(true);
    const auto r = static_cast<int64_t>(shape.size());
    EXPECT_EQ(to_vector(transpose(a, r - 2, r - 1)), to_vector(transpose(recorded, r - 2, r - 1)));
    EXPECT_EQ(to_vector(transpose(a, -1, -2)), to_vector(transpose(recorded, r - 1, r - 2)));
    EXPECT_EQ(transpose(a, -1, -2).shape(), transpose(recorded, -1, -2).shape());
  }
}

TEST(ShapeOpsTest, IndexSelectInferencePathMatchesTheRecordedPath) {
  std::mt19937_64 rng(55);
  const TensorD x = random_uniform({2, 6, 3}, rng);
  TensorD leaf = x.clone();
  leaf.set_requires_grad(true);
  for (int64_t dim = 0; dim < 3; ++dim) {
    const std::vector<int64_t> picks = dim == 0 ? std::vector<int64_t>{1, 0, 1} : std::vector<int64_t>{2, 0, 2, 1};
    const TensorD direct = index_select(x, dim, picks);
    const TensorD recorded = index_select(leaf, dim, picks);
    EXPECT_EQ(direct.shape(), recorded.shape());
    EXPECT_EQ(to_vector(direct), to_vector(recorded)) << "dim " << dim;
  }
}

TEST(ShapeOpsTest, RejectsBadArguments) {
  const TensorD x = TensorD::zeros({2, 3});
  EXPECT_THROW(reshape(x, {4, 2}), std::invalid_argument);
  EXPECT_THROW(slice(x, 1, 2, 2), std::out_of_range);
  EXPECT_THROW(index_select(x, 1, {3}), std::out_of_range);
  EXPECT_THROW(concat<double>({x, TensorD::zeros({2, 2})}, 0), std::invalid_argument);
}

TEST(ShapeOpsGradcheck, GatherAndScatterAdd) {
  std::mt19937_64 rng(51);
  const auto index = std::make_shared<const std::vector<int64_t>>(std::vector<int64_t>{0, 3, 3, 5, 1});
  const TensorD x = random_uniform({6}, rng);
  const TensorD g = random_uniform({5}, rng);
  EXPECT_TRUE(gradients_are_correct([index](const Inputs& in) { return gather(in[0], index, {5}); }, {x}));
  EXPECT_TRUE(gradients_are_correct([index](const Inputs& in) { return scatter_add(in[0], index, {6}); }, {g}));
}

TEST(ShapeOpsGradcheck, ReshapeTransposeSlice) {
  std::mt19937_64 rng(52);
  const TensorD x = random_uniform({2, 3, 4}, rng);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return reshape(in[0], {6, 4}); }, {x}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return transpose(in[0], 1, 2); }, {x}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return slice(in[0], 2, 1, 2); }, {x}));
}

TEST(ShapeOpsGradcheck, IndexSelectAndConcat) {
  std::mt19937_64 rng(53);
  const TensorD x = random_uniform({2, 5, 3}, rng);
  const TensorD y = random_uniform({2, 2, 3}, rng);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return index_select(in[0], 1, {4, 0, 0, 2}); }, {x}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return concat<double>({in[0], in[1]}, 1); }, {x, y}));
}

}  // namespace
}  // namespace motion
