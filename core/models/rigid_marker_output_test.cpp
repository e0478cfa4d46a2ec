// The rigid output layer: group distances constant in every frame whatever
// the parameters, a rigid body's motion reproduced through encode/forward,
// finite-difference gradients (first and second order), shape errors.
#include "core/models/rigid_marker_output.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/mocap/naming/markers.h"
#include "core/mocap/preprocessing/sampling.h"
#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::random_uniform;

// A body of rigid groups (head, thorax, pelvis) moved by a random rotation
// and translation per frame, free markers random: N motions of T frames, metres.
std::vector<FeatureMatrix> rigid_bodies(int n, int frames, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d base[11] = {{-0.08, 0.09, 1.70},  {0.08, 0.09, 1.70},  {-0.07, -0.10, 1.68},
                                    {0.07, -0.10, 1.68},  {0.00, -0.08, 1.45}, {-0.19, 0.0, 1.43},
                                    {0.19, 0.0, 1.43},    {-0.12, 0.10, 1.00}, {0.12, 0.10, 1.00},
                                    {-0.05, -0.10, 1.05}, {0.05, -0.10, 1.05}};
  std::vector<FeatureMatrix> out;
  for (int i = 0; i < n; ++i) {
    FeatureMatrix m(frames, kFeatureCount);
    for (int t = 0; t < frames; ++t) {
      for (int marker = 0; marker < 11; ++marker) {
        // Each group moves on its own (a head turns on the neck).
        const int group = marker < 4 ? 0 : marker < 7 ? 1 : 2;
        std::mt19937_64 pose(seed * 1000 + static_cast<uint64_t>(i * 100 + t * 3 + group));
        const Eigen::Matrix3d r = (Eigen::AngleAxisd(3.0 * u(pose), Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(0.3 * u(pose), Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
        const Eigen::Vector3d shift(u(pose), u(pose), 0.05 * u(pose));
        const Eigen::Vector3d p = r * base[marker] + shift;
        for (int a = 0; a < 3; ++a) m(t, 3 * marker + a) = static_cast<float>(p[a]);
      }
      for (int marker = 11; marker < kMarkerCount; ++marker) {
        for (int a = 0; a < 3; ++a) m(t, 3 * marker + a) = static_cast<float>(u(rng));
      }
    }
    out.push_back(m);
  }
  return out;
}

struct Fitted {
  RigidMarkerOutput<double> layer;
  FeatureNormalization normalization;
  TensorF x;  // normalised (N, T, 48)
};

void fit_on_rigid_bodies(Fitted& f, int n, int frames) {
  const std::vector<FeatureMatrix> motions = rigid_bodies(n, frames, 7);
  f.normalization = FeatureNormalization::fit(motions);
  f.x = TensorF::empty({n, frames, kFeatureCount});
  for (int i = 0; i < n; ++i) {
    const FeatureMatrix normalised = f.normalization.applied(motions[static_cast<std::size_t>(i)]);
    std::copy_n(normalised.data(), frames * kFeatureCount, f.x.data() + i * frames * kFeatureCount);
  }
  f.layer.fit(f.x, f.normalization);
}

double distance(const TensorD& metres, int64_t b, int64_t t, int m1, int m2, int64_t frames) {
  const double* row = metres.data() + (b * frames + t) * kFeatureCount;
  double s = 0;
  for (int a = 0; a < 3; ++a) s += (row[3 * m1 + a] - row[3 * m2 + a]) * (row[3 * m1 + a] - row[3 * m2 + a]);
  return std::sqrt(s);
}

TensorD to_metres(const TensorD& normalised, const FeatureNormalization& n) {
  TensorD out = normalised.clone();
  for (int64_t i = 0; i < out.numel(); ++i) {
    const auto c = static_cast<std::size_t>(i % kFeatureCount);
    out.data()[i] = out.data()[i] * n.stddev()[c] + n.mean()[c];
  }
  return out;
}

// To 0.1 micrometre: the norm floor (kNormFloor) shortens small direction vectors by ~1e-8 relative.
TEST(RigidMarkerOutputTest, GroupDistancesAreTheTemplatesInEveryFrameForAnyParameters) {
  Fitted f;
  fit_on_rigid_bodies(f, 4, 6);
  std::mt19937_64 rng(3);
  const int64_t frames = 9;
  const TensorD params = random_uniform({3, frames, kRigidOutputParameters}, rng, -3, 3);
  const TensorD metres = to_metres(f.layer.forward(params), f.normalization);
  for (const RigidMarkerGroup& group : rigid_marker_groups()) {
    for (std::size_t i = 0; i < group.markers.size(); ++i) {
      for (std::size_t j = i + 1; j < group.markers.size(); ++j) {
        const double first = distance(metres, 0, 0, group.markers[i], group.markers[j], frames);
        EXPECT_GT(first, 0.05) << group.name;
        for (int64_t b = 0; b < 3; ++b) {
          for (int64_t t = 0; t < frames; ++t) {
            EXPECT_NEAR(distance(metres, b, t, group.markers[i], group.markers[j], frames), first, 1e-7)
                << group.name << " markers " << group.markers[i] << "-" << group.markers[j];
          }
        }
      }
    }
  }
}

TEST(RigidMarkerOutputTest, ARigidBodysMotionIsReproducedThroughEncodeAndForward) {
  Fitted f;
  fit_on_rigid_bodies(f, 5, 8);
  TensorD x = TensorD::empty(f.x.shape());
  for (int64_t i = 0; i < x.numel(); ++i) x.data()[i] = f.x.data()[i];
  const TensorD back = f.layer.forward(f.layer.encode(x));
  const TensorD a = to_metres(x, f.normalization), b = to_metres(back, f.normalization);
  EXPECT_LT(test::max_abs_difference(a, b), 2e-6);  // metres; float data
}

TEST(RigidMarkerOutputTest, TheTemplateIsTheBodysShape) {
  Fitted f;
  fit_on_rigid_bodies(f, 3, 4);
  // Head front width 0.16 m, thorax shoulder width 0.38 m.
  const double* t = f.layer.marker_template.data();
  auto norm = [&](int r1, int r2) {
    double s = 0;
    for (int a = 0; a < 3; ++a) s += (t[3 * r1 + a] - t[3 * r2 + a]) * (t[3 * r1 + a] - t[3 * r2 + a]);
    return std::sqrt(s);
  };
  EXPECT_NEAR(norm(0, 1), 0.16, 1e-6);
  EXPECT_NEAR(norm(5, 6), 0.38, 1e-6);
  // The right axis of the head frame is the template's first axis.
  EXPECT_NEAR(t[3 * 1] - t[3 * 0], 0.16, 1e-6);
}

TEST(RigidMarkerOutputTest, GradientsFirstAndSecondOrder) {
  Fitted f;
  fit_on_rigid_bodies(f, 2, 4);
  std::mt19937_64 rng(5);
  const TensorD params = random_uniform({1, 2, kRigidOutputParameters}, rng, -1, 1);
  EXPECT_TRUE(gradients_are_correct([&](const std::vector<TensorD>& in) { return f.layer.forward(in[0]); }, {params},
                                    {1e-6, 1e-6, 1e-4}));
}

TEST(RigidMarkerOutputTest, WrongShapesAreRefusedNamingTheShape) {
  RigidMarkerOutput<double> layer;
  EXPECT_THROW(layer.forward(TensorD::zeros({2, 3, 48})), std::invalid_argument);
  EXPECT_THROW(layer.forward(TensorD::zeros({3, 42})), std::invalid_argument);
  EXPECT_THROW(layer.fit(TensorF::zeros({2, 3, 42}), FeatureNormalization()), std::invalid_argument);
}

}  // namespace
}  // namespace motion

namespace motion {
namespace {

TEST(RigidMarkerOutputTest, GroundedToesNeverGoBelowTheTrainingMotionsFloor) {
  RigidMarkerOutput<double> layer(/*grounded_toes=*/true);
  ASSERT_TRUE(layer.grounded_toes());
  Fitted f;
  fit_on_rigid_bodies(f, 4, 6);
  layer.fit(f.x, f.normalization);
  const double floor_left = layer.toe_floor.data()[0];
  std::mt19937_64 rng(9);
  const TensorD params = random_uniform({4, 8, kRigidOutputParameters}, rng, -20, 20);
  const TensorD metres = to_metres(layer.forward(params), f.normalization);
  const TensorD plain = to_metres(f.layer.forward(params), f.normalization);
  int below_in_plain = 0;
  for (int64_t r = 0; r < metres.numel() / kFeatureCount; ++r) {
    EXPECT_GE(metres.data()[r * kFeatureCount + 3 * 13 + 2], floor_left - 1e-9);
    below_in_plain += plain.data()[r * kFeatureCount + 3 * 13 + 2] < floor_left;
    // Well above the floor the height is the ungrounded one; the other coordinates always are.
    const double z = plain.data()[r * kFeatureCount + 3 * 13 + 2];
    if (z > floor_left + 0.1) {
      EXPECT_NEAR(metres.data()[r * kFeatureCount + 3 * 13 + 2], z, 1e-9);
    }
    EXPECT_NEAR(metres.data()[r * kFeatureCount + 3 * 13], plain.data()[r * kFeatureCount + 3 * 13], 1e-12);
  }
  EXPECT_GT(below_in_plain, 0);  // the parameters do ask for toes under the floor
  const TensorD small = random_uniform({1, 2, kRigidOutputParameters}, rng, -1, 1);
  EXPECT_TRUE(gradients_are_correct([&](const std::vector<TensorD>& in) { return layer.forward(in[0]); }, {small},
                                    {1e-6, 1e-6, 1e-4}));
}

}  // namespace
}  // namespace motion

namespace motion {
namespace {

TEST(RigidMarkerOutputTest, HandsWithinReachNeverGoFartherThanTheTrainingMotionsReach) {
  RigidMarkerOutput<double> layer(/*grounded_toes=*/true, /*hands_within_reach=*/true);
  ASSERT_TRUE(layer.hands_within_reach());
  Fitted f;
  fit_on_rigid_bodies(f, 4, 6);
  layer.fit(f.x, f.normalization);
  const double reach[2] = {layer.reach_limit.data()[0], layer.reach_limit.data()[1]};
  ASSERT_GT(reach[0], 0.1);
  std::mt19937_64 rng(11);
  const int64_t frames = 8;
  const TensorD params = random_uniform({4, frames, kRigidOutputParameters}, rng, -20, 20);
  const TensorD metres = to_metres(layer.forward(params), f.normalization);
  const TensorD plain = to_metres(f.layer.forward(params), f.normalization);
  int beyond_in_plain = 0, near_in_plain = 0;
  for (int64_t b = 0; b < 4; ++b) {
    for (int64_t t = 0; t < frames; ++t) {
      for (int k = 0; k < 2; ++k) {
        const int hand = 11 + k, shoulder = 5 + k;
        const double d = distance(metres, b, t, hand, shoulder, frames);
        const double d_plain = distance(plain, b, t, hand, shoulder, frames);
        EXPECT_LE(d, reach[k] + 1e-9);
        beyond_in_plain += d_plain > reach[k];
        // Well inside the reach the hand is where it was asked to be.
        if (d_plain < reach[k] - 0.1) {
          ++near_in_plain;
          for (int a = 0; a < 3; ++a) {
            const int64_t at = (b * frames + t) * kFeatureCount + 3 * hand + a;
            EXPECT_NEAR(metres.data()[at], plain.data()[at], 1e-9);
          }
        }
      }
    }
  }
  EXPECT_GT(beyond_in_plain, 0);  // the parameters do ask for hands out of reach
  EXPECT_GT(near_in_plain, 0);
  // The shoulders and the other markers are the grounded layer's.
  RigidMarkerOutput<double> grounded(/*grounded_toes=*/true);
  grounded.fit(f.x, f.normalization);
  const TensorD grounded_metres = to_metres(grounded.forward(params), f.normalization);
  for (int64_t i = 0; i < metres.numel(); ++i) {
    const int64_t column = i % kFeatureCount;
    if (column >= 33 && column < 39) continue;  // LHND, RHND
    EXPECT_NEAR(metres.data()[i], grounded_metres.data()[i], 1e-12);
  }
  // Gradients inside the reach and in its limited part.
  for (const double scale : {1.0, 20.0}) {
    const TensorD x = random_uniform({1, 2, kRigidOutputParameters}, rng, -scale, scale);
    EXPECT_TRUE(gradients_are_correct([&](const std::vector<TensorD>& in) { return layer.forward(in[0]); }, {x},
                                      {1e-6, 1e-6, 1e-4}))
        << "parameters within +/-" << scale;
  }
}

}  // namespace
}  // namespace motion

namespace motion {
namespace {

TEST(RigidMarkerOutputTest, LegsWithinReachKeepEachToeNearItsHip) {
  RigidMarkerOutput<double> layer(/*grounded_toes=*/true, /*hands_within_reach=*/true, /*legs_within_reach=*/true);
  ASSERT_TRUE(layer.legs_within_reach());
  Fitted f;
  fit_on_rigid_bodies(f, 4, 6);
  layer.fit(f.x, f.normalization);
  const double reach[2] = {layer.leg_limit.data()[0], layer.leg_limit.data()[1]};
  ASSERT_GT(reach[0], 0.1);
  std::mt19937_64 rng(13);
  const int64_t frames = 8;
  const TensorD params = random_uniform({4, frames, kRigidOutputParameters}, rng, -20, 20);
  const TensorD metres = to_metres(layer.forward(params), f.normalization);
  RigidMarkerOutput<double> hands(/*grounded_toes=*/true, /*hands_within_reach=*/true);
  hands.fit(f.x, f.normalization);
  const TensorD plain = to_metres(hands.forward(params), f.normalization);
  int beyond_in_plain = 0;
  for (int64_t b = 0; b < 4; ++b) {
    for (int64_t t = 0; t < frames; ++t) {
      for (int k = 0; k < 2; ++k) {
        const int toe = 13 + k, hip = 7 + k;
        EXPECT_LE(distance(metres, b, t, toe, hip, frames), reach[k] + 1e-9);
        beyond_in_plain += distance(plain, b, t, toe, hip, frames) > reach[k];
      }
    }
  }
  EXPECT_GT(beyond_in_plain, 0);  // the parameters do ask for toes out of reach
  // Every marker but the toes is the hands-within-reach layer's.
  for (int64_t i = 0; i < metres.numel(); ++i) {
    const int64_t column = i % kFeatureCount;
    if (column >= 39 && column < 45) continue;  // LTOE, RTOE
    EXPECT_NEAR(metres.data()[i], plain.data()[i], 1e-12);
  }
  for (const double scale : {1.0, 20.0}) {
    const TensorD x = random_uniform({1, 2, kRigidOutputParameters}, rng, -scale, scale);
    EXPECT_TRUE(gradients_are_correct([&](const std::vector<TensorD>& in) { return layer.forward(in[0]); }, {x},
                                      {1e-6, 1e-6, 1e-4}))
        << "parameters within +/-" << scale;
  }
}

}  // namespace
}  // namespace motion
