// Simulated participants: statures and proportions from the anthropometric
// table, about 10 % left-handers, deterministic per seed and index.
#include "core/sim/participant.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motion::sim {
namespace {

TEST(SimParticipantTest, StatureAndProportionsFollowTheTable) {
  const auto people = make_participants(20190901, 200);
  ASSERT_EQ(people.size(), 200u);
  double sum = 0;
  for (const Participant& p : people) {
    const Anthropometry& b = p.body;
    EXPECT_GE(b.stature, 1.55);
    EXPECT_LE(b.stature, 1.90);
    sum += b.stature;
    const double h = b.stature;
    // Drillis & Contini / Winter fractions, up to the personal deviation.
    EXPECT_NEAR(b.shoulder_height / h, 0.818, 0.03);
    EXPECT_NEAR(b.hip_height / h, 0.530, 0.03);
    EXPECT_NEAR(b.arm_reach / h, 0.372, 0.02);
    EXPECT_GT(b.c7_height, b.shoulder_height);
    EXPECT_GT(b.neck_height, b.c7_height - 0.05);
    EXPECT_LT(b.hand_drop, b.arm_reach);  // the hanging hand is within reach
    EXPECT_GT(b.shoulder_width, b.asis_width);
    EXPECT_GT(p.style.tempo, 0.5);
    EXPECT_LT(p.style.tempo, 2.0);
  }
  EXPECT_NEAR(sum / 200, 1.72, 0.02);
  EXPECT_EQ(people[0].id, "P01");
  EXPECT_EQ(people[12].id, "P13");
  EXPECT_EQ(people[199].id, "P200");
}

TEST(SimParticipantTest, AboutTenPercentLeftHanded) {
  for (uint64_t seed : {1u, 2u, 3u, 20190901u}) {
    const auto people = make_participants(seed, 13);
    int left = 0;
    for (const Participant& p : people) left += p.dominant_hand == Hand::kLeft ? 1 : 0;
    EXPECT_GE(left, 1) << seed;  // floor(1.3 + u)
    EXPECT_LE(left, 2) << seed;
  }
  int left = 0;
  for (const Participant& p : make_participants(5, 1000)) left += p.dominant_hand == Hand::kLeft ? 1 : 0;
  EXPECT_GE(left, 100);
  EXPECT_LE(left, 101);
}

TEST(SimParticipantTest, DeterministicPerSeedAndIndependentOfCount) {
  const auto a = make_participants(77, 13), b = make_participants(77, 13), c = make_participants(78, 13);
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].body.stature, b[i].body.stature);
    EXPECT_EQ(a[i].style.tempo, b[i].style.tempo);
    EXPECT_EQ(a[i].preference.bimanual, b[i].preference.bimanual);
    differ += a[i].body.stature != c[i].body.stature ? 1 : 0;
  }
  EXPECT_EQ(differ, 13);  // another seed, other people
  // Participant k's body and style do not depend on how many there are.
  const Participant alone = make_participant(77, 5, a[5].dominant_hand);
  EXPECT_EQ(alone.body.stature, a[5].body.stature);
  EXPECT_EQ(alone.style.sharpness, a[5].style.sharpness);
}

TEST(SimParticipantTest, PeopleDifferInStyle) {
  const auto people = make_participants(20190901, 13);
  double lo = 10, hi = 0;
  for (const Participant& p : people) {
    lo = std::min(lo, p.style.tempo);
    hi = std::max(hi, p.style.tempo);
  }
  EXPECT_GT(hi / lo, 1.2);  // tempo spread between people
}

}  // namespace
}  // namespace motion::sim
