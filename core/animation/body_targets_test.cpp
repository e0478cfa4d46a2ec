// Body targets: the rig's axes, the scale about the floor under the bowl's
// start (which so stays where it was), and resampling over the span.
#include "core/animation/body_targets.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/mocap/preprocessing/gap_filling.h"
#include "tests/support/simulated_trials.h"

namespace motion {
namespace {

TEST(BodyTargetsTest, ScaleToTheRigAboutTheFloorUnderTheBowlsStart) {
  Trial trial = test::simulated_study_trial();
  fill_gaps(trial);
  const Skeleton skeleton = fit_skeleton(trial);
  const BodyTargetTrack track = body_targets(skeleton, trial, 0.8);
  const double leg = 0.5 * (skeleton.lengths.thigh[0] + skeleton.lengths.shank[0] + skeleton.lengths.thigh[1] +
                            skeleton.lengths.shank[1]);
  EXPECT_DOUBLE_EQ(track.scale, 0.8 / leg);
  ASSERT_TRUE(track.has_bowl);
  ASSERT_EQ(track.frames.size(), static_cast<std::size_t>(trial.frames));
  const int64_t bowl = trial.marker_index("BOWL");
  // The bowl's first sample keeps its floor position (rig X = x, Z = -y); its height scales.
  const Eigen::Vector3d first = track.frames[0].bowl;
  EXPECT_NEAR(first.x(), trial.at(0, bowl, 0), 1e-12);
  EXPECT_NEAR(first.z(), -trial.at(0, bowl, 1), 1e-12);
  EXPECT_NEAR(first.y(), track.scale * trial.at(0, bowl, 2), 1e-12);
  // Distances scale by the scale.
  const int64_t f = trial.frames / 2, lhnd = trial.marker_index("LHND");
  const Eigen::Vector3d hand(trial.at(f, lhnd, 0), trial.at(f, lhnd, 1), trial.at(f, lhnd, 2));
  const Eigen::Vector3d bowl_at(trial.at(f, bowl, 0), trial.at(f, bowl, 1), trial.at(f, bowl, 2));
  const auto& t = track.frames[static_cast<std::size_t>(f)];
  EXPECT_NEAR((t.hand[0] - t.bowl).norm(), track.scale * (hand - bowl_at).norm(), 1e-12);
}

TEST(BodyTargetsTest, ResamplesOverTheSpanThroughTheKnots) {
  Trial trial = test::simulated_study_trial();
  fill_gaps(trial);
  const BodyTargetTrack track = body_targets(fit_skeleton(trial), trial, 0.86);
  const double span = static_cast<double>(trial.frames - 1) / trial.frame_rate_hz;
  const int64_t n = resampled_frame_count(track, 24);
  EXPECT_EQ(n, static_cast<int64_t>(std::floor(span * 24 + 1e-9)) + 1);
  const std::vector<BodyTargets> out = resample_body_targets(track, 24, n);
  ASSERT_EQ(out.size(), static_cast<std::size_t>(n));
  // Time 0 is the first knot exactly; orientations stay unit quaternions.
  EXPECT_NEAR((out[0].toe[1] - track.frames[0].toe[1]).norm(), 0, 1e-12);
  EXPECT_LT(out[0].pelvis.angularDistance(track.frames[0].pelvis), 1e-12);
  for (const BodyTargets& b : out) EXPECT_NEAR(b.thorax.norm(), 1, 1e-12);
}

}  // namespace
}  // namespace motion
