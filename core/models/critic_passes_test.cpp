// run_critic_passes against calling critic.forward and gradient_penalty one
// after another, at one and two threads, with and without batch norm; the
// penalty keeps its graph (it is differentiated again in the critic step).
#include "core/models/critic_passes.h"

#include <gtest/gtest.h>

#include <random>

#include "core/autograd/engine.h"
#include "core/parallel/thread_pool.h"
#include "tests/support/gradcheck.h"

namespace motion {
namespace {

void expect_near(const TensorD& a, const TensorD& b) {
  ASSERT_EQ(a.shape(), b.shape());
  for (int64_t i = 0; i < a.numel(); ++i) EXPECT_NEAR(a.data()[i], b.data()[i], 1e-12) << "element " << i;
}

void expect_passes_match_serial_calls(bool batch_norm, int threads) {
  std::mt19937_64 data(4);
  const TensorD real = test::random_uniform({3, 8, 4}, data);
  const TensorD fake = test::random_uniform({3, 8, 4}, data);
  const TensorD y = test::random_uniform({3, 2}, data);
  const TensorD other_y = test::random_uniform({3, 2}, data);
  const TensorD eps = test::random_uniform({3, 1, 1}, data);
  const CriticConfig config{2, 8, 4, batch_norm, 1};
  Rng init_a(9), init_b(9);
  Critic<double> serial(config, init_a), concurrent(config, init_b);
  serial.set_training(true);
  concurrent.set_training(true);
  const std::vector<TensorD> expected{serial.forward(real, y), serial.forward(fake, y), serial.forward(real, other_y)};
  const TensorD expected_penalty = gradient_penalty(serial, real, fake, y, eps);
  set_num_threads(threads);
  const CriticPassResults<double> got =
      run_critic_passes<double>(concurrent, {{real, y}, {fake, y}, {real, other_y}}, {real, fake, y, eps});
  ASSERT_EQ(got.scores.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) expect_near(got.scores[i], expected[i]);
  expect_near(got.penalty, expected_penalty);
  ASSERT_TRUE(got.penalty.requires_grad());
  const auto w = concurrent.c1->weight;
  const auto expected_grad = grad<double>({expected_penalty}, {serial.c1->weight})[0];
  expect_near(grad<double>({got.penalty}, {w})[0], expected_grad);
}

TEST(CriticPassesTest, MatchSerialCallsAtOneAndTwoThreads) {
  const int threads = num_threads();
  for (const bool batch_norm : {false, true}) {
    for (const int t : {1, 2}) expect_passes_match_serial_calls(batch_norm, t);
  }
  set_num_threads(threads);
}

TEST(CriticPassesTest, NoPenaltyWithoutEps) {
  std::mt19937_64 data(5);
  Rng init(3);
  Critic<double> critic({0, 8, 4, false, 1}, init);
  const TensorD x = test::random_uniform({2, 8, 4}, data);
  const CriticPassResults<double> got = run_critic_passes<double>(critic, {{x, TensorD()}}, {});
  EXPECT_FALSE(got.penalty.defined());
  expect_near(got.scores[0], critic.forward(x, TensorD()));
}

}  // namespace
}  // namespace motion
