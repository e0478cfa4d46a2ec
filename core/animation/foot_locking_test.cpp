// Foot contacts by height, and locking: a planted toe that drifts is held
// still, a swinging toe is left alone.
#include "core/animation/foot_locking.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace motion {
namespace {

// Left toe: planted (height 0.01) for frames 0-29 while drifting 1 mm per
// frame, then lifted; right toe always in the air.
ToeTrack drifting_step() {
  ToeTrack toes;
  for (int f = 0; f < 60; ++f) {
    const double lift = f < 30 ? 0.0 : 0.1 * std::sin((f - 30) / 30.0 * 3.14159);
    toes.push_back({Eigen::Vector3d(0.001 * f, 0.01 + lift, 0.0), Eigen::Vector3d(0.2, 0.3 + 0.001 * f, 0.01 * f)});
  }
  return toes;
}

TEST(FootLockingTest, DetectsPlantedToesByHeightAboveTheirLowestPoint) {
  const FootContacts c = detect_foot_contacts(drifting_step());
  EXPECT_TRUE(c[0][0] && c[29][0]);
  EXPECT_FALSE(c[45][0]);
  EXPECT_TRUE(c[0][1]);    // the right toe's lowest frames are its first ones
  EXPECT_FALSE(c[59][1]);  // 5.9 cm above them
}

TEST(FootLockingTest, HoldsAPlantedToeStillAndLeavesTheSwingAlone) {
  ToeTrack toes = drifting_step();
  const ToeTrack before = toes;
  FootContacts contacts = detect_foot_contacts(toes);
  for (auto& c : contacts) c[1] = false;
  lock_planted_toes(toes, contacts, 100);
  std::size_t run = 0;
  double mean = 0;
  for (; contacts[run][0]; ++run) mean += before[run][0].x();
  mean /= static_cast<double>(run);
  ASSERT_GE(run, 30u);
  for (std::size_t f = 0; f < run; ++f) EXPECT_NEAR(toes[f][0].x(), mean, 1e-12) << f;  // the run's mean
  for (std::size_t f = 0; f < toes.size(); ++f) {
    EXPECT_EQ(toes[f][0].y(), before[f][0].y());  // heights kept
    EXPECT_EQ(toes[f][1], before[f][1]);          // not planted: untouched
  }
  EXPECT_EQ(toes[59][0], before[59][0]);  // beyond the blend
}

TEST(FootLockingTest, RefusesMismatchedInput) {
  ToeTrack toes = drifting_step();
  EXPECT_THROW(lock_planted_toes(toes, FootContacts(3), 100), std::invalid_argument);
  EXPECT_THROW(lock_planted_toes(toes, detect_foot_contacts(toes), 0), std::invalid_argument);
}

}  // namespace
}  // namespace motion
