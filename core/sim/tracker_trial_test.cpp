// Simulated tracker trials: the set's points in order with BOWL last, at the
// tracker's rate; exact joints keep their bone lengths and sit where the
// body's markers put the joints; each error (noise growing with distance and
// occlusion, jitter, dropped frames, left/right swaps, lost limbs, the bowl's
// detections) appears at its rate and only when asked; the same seed gives the
// same trial; the virtual markers of a tracker trial land near the markers;
// bad options are refused naming the option.
#include "core/sim/tracker_trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/mocap/naming/markers.h"
#include "core/sim/corpus.h"
#include "core/sim/trial_simulator.h"

namespace motion::sim {
namespace {

using Eigen::Vector3d;

const CorpusPlan& default_plan() {
  static const CorpusPlan plan = plan_corpus(SimulatorConfig{});
  return plan;
}

// Every effect off: the exact joints at the tracker's rate.
TrackerOptions exact(PointSet set) {
  TrackerOptions o;
  o.point_set = set;
  o.noise_m = o.bowl_noise_m = o.jitter_s = o.drop_fraction = o.bowl_drop_fraction = 0;
  o.swap_rate_hz = o.lost_limb_rate_hz = 0;
  return o;
}

Trial tracked(std::size_t i, const TrackerOptions& o) {
  const CorpusPlan& plan = default_plan();
  const TrialCondition& c = plan.trials.at(i);
  return render_tracker_trial(plan.participant_of(c), c, plan_corpus_trial(plan, i), o);
}

Vector3d point(const Trial& t, int64_t f, const std::string& name) {
  const int64_t m = t.required_marker_index(name);
  return {t.at(f, m, 0), t.at(f, m, 1), t.at(f, m, 2)};
}

int64_t missing_frames(const Trial& t, const std::string& name) {
  int64_t n = 0;
  for (int64_t f = 0; f < t.frames; ++f) n += !std::isfinite(point(t, f, name).x());
  return n;
}

TEST(TrackerTrialTest, TheSetsPointsAtTheTrackersRate) {
  for (const PointSet set : {PointSet::kKinectV2, PointSet::kMediaPipePose}) {
    TrackerOptions o = exact(set);
    o.rate_hz = 15;
    const Trial t = tracked(5, o);
    EXPECT_EQ(t.marker_names, point_set_names(set));
    EXPECT_EQ(t.marker_names.back(), "BOWL");
    EXPECT_EQ(t.frame_rate_hz, 15);
    const Trial markers = simulate_corpus_trial(default_plan(), 5);
    const double duration = static_cast<double>(markers.frames - 1) / markers.frame_rate_hz;
    EXPECT_EQ(t.frames, static_cast<int64_t>(std::floor(duration * 15)) + 1);
    EXPECT_EQ(t.labels, markers.labels);
    EXPECT_EQ(t.id, markers.id);
    for (double v : t.positions) ASSERT_TRUE(std::isfinite(v));
  }
}

TEST(TrackerTrialTest, ExactJointsKeepTheirBonesAndSitAtTheMarkersJoints) {
  const Trial k = tracked(40, exact(PointSet::kKinectV2));
  const Trial m = simulate_corpus_trial(default_plan(), 40);
  const auto length = [&](int64_t f, const char* a, const char* b) { return (point(k, f, a) - point(k, f, b)).norm(); };
  for (const auto& [a, b] : {std::pair{"ShoulderLeft", "ElbowLeft"},
                             {"ElbowRight", "WristRight"},
                             {"HipLeft", "KneeLeft"},
                             {"KneeRight", "AnkleRight"}}) {
    const double first = length(0, a, b);
    for (int64_t f = 0; f < k.frames; ++f) EXPECT_NEAR(length(f, a, b), first, 1e-3) << a << "-" << b << " frame " << f;
  }
  // At the same instants: the hand joint near the hand marker, the shoulders at the acromion markers' place.
  for (int64_t f = 0; f < k.frames; f += 7) {
    const auto mf = static_cast<int64_t>(std::llround(static_cast<double>(f) / 30.0 * m.frame_rate_hz));
    const auto marker = [&](int i) { return Vector3d(m.at(mf, i, 0), m.at(mf, i, 1), m.at(mf, i, 2)); };
    if (!marker(11).allFinite() || !marker(6).allFinite() || !marker(15).allFinite()) continue;  // a gap
    EXPECT_LT((point(k, f, "HandLeft") - marker(11)).norm(), 0.08) << f;
    EXPECT_LT((point(k, f, "ShoulderRight") - marker(6)).norm(), 0.03) << f;
    EXPECT_LT((point(k, f, "BOWL") - marker(15)).norm(), 0.2) << f;  // the centre, not the rim marker
  }
}

TEST(TrackerTrialTest, NoiseGrowsWithDistanceAndOcclusion) {
  TrackerOptions noisy = exact(PointSet::kKinectV2);
  noisy.noise_m = 0.02;
  const Trial clean = tracked(12, exact(PointSet::kKinectV2)), t = tracked(12, noisy);
  double sum = 0;
  int64_t n = 0;
  for (std::size_t i = 0; i < t.positions.size(); i += 3) {
    if (i % (3 * static_cast<std::size_t>(t.markers())) == 3 * static_cast<std::size_t>(t.markers() - 1)) continue;
    const double d = t.positions[i] - clean.positions[i];
    sum += d * d;
    ++n;
  }
  const double sd = std::sqrt(sum / static_cast<double>(n));
  EXPECT_GT(sd, 0.02);  // at least the reference noise: farther or occluded joints get more
  EXPECT_LT(sd, 0.04);  // never past the cap
}

TEST(TrackerTrialTest, DropsSwapsAndLostLimbsAppearAtTheirRates) {
  TrackerOptions o = exact(PointSet::kMediaPipePose);
  o.drop_fraction = 0.1;
  o.bowl_drop_fraction = 0.2;
  int64_t frames = 0, dropped = 0, bowl_missing = 0;
  for (std::size_t i = 0; i < 30; ++i) {
    const Trial t = tracked(i * 11, o);
    frames += t.frames;
    dropped += missing_frames(t, "nose");
    bowl_missing += missing_frames(t, "BOWL");
  }
  EXPECT_NEAR(static_cast<double>(dropped) / static_cast<double>(frames), 0.1, 0.03);
  EXPECT_NEAR(static_cast<double>(bowl_missing) / static_cast<double>(frames), 0.1 + 0.9 * 0.2, 0.04);

  TrackerOptions swaps = exact(PointSet::kKinectV2);
  swaps.swap_rate_hz = 2;
  const Trial clean = tracked(3, exact(PointSet::kKinectV2)), swapped = tracked(3, swaps);
  int64_t exchanged = 0;
  for (int64_t f = 0; f < clean.frames; ++f) {
    if ((point(swapped, f, "HandLeft") - point(clean, f, "HandLeft")).norm() < 1e-12) continue;
    ++exchanged;
    EXPECT_LT((point(swapped, f, "HandLeft") - point(clean, f, "HandRight")).norm(), 1e-12) << f;
    EXPECT_LT((point(swapped, f, "Head") - point(clean, f, "Head")).norm(), 1e-12) << f;
  }
  EXPECT_GT(exchanged, 0);

  TrackerOptions lost = exact(PointSet::kKinectV2);
  lost.lost_limb_rate_hz = 1;
  const Trial limbs = tracked(3, lost);
  int64_t limb_gaps = 0;
  for (const char* name : {"WristLeft", "WristRight", "KneeLeft", "KneeRight"})
    limb_gaps += missing_frames(limbs, name);
  EXPECT_GT(limb_gaps, 0);
  EXPECT_EQ(missing_frames(limbs, "SpineMid"), 0);  // the trunk is never lost
}

TEST(TrackerTrialTest, TheSameSeedGivesTheSameTrialAndTheDefaultsAreNoisy) {
  TrackerOptions o;
  o.point_set = PointSet::kKinectV2;
  const Trial a = tracked(7, o), b = tracked(7, o);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    if (std::isnan(a.positions[i])) {
      EXPECT_TRUE(std::isnan(b.positions[i]));
    } else {
      EXPECT_EQ(a.positions[i], b.positions[i]);
    }
  }
  const Trial clean = tracked(7, exact(PointSet::kKinectV2));
  EXPECT_NE(a.positions[3], clean.positions[3]);
}

TEST(TrackerTrialTest, VirtualMarkersOfATrackerTrialLandNearTheMarkers) {
  const Trial k = tracked(20, exact(PointSet::kKinectV2));
  const Trial virtual_markers = canonical_from_joints(k, PointSet::kKinectV2);
  const Trial m = simulate_corpus_trial(default_plan(), 20);
  for (int64_t f = 0; f < k.frames; f += 5) {
    const auto mf = static_cast<int64_t>(std::llround(static_cast<double>(f) / 30.0 * m.frame_rate_hz));
    for (const int marker : {5, 6, 13, 14}) {  // shoulders and toes
      const Vector3d v(virtual_markers.at(f, marker, 0), virtual_markers.at(f, marker, 1),
                       virtual_markers.at(f, marker, 2));
      const Vector3d r(m.at(mf, marker, 0), m.at(mf, marker, 1), m.at(mf, marker, 2));
      if (!r.allFinite()) continue;  // a gap of the marker trial
      ASSERT_TRUE(v.allFinite()) << f;
      EXPECT_LT((v - r).norm(), 0.12) << kMarkerNames[static_cast<std::size_t>(marker)] << " frame " << f;
    }
  }
}

TEST(TrackerTrialTest, BadOptionsAreRefusedNamingTheOption) {
  TrackerOptions o;
  o.point_set = PointSet::kKinectV2;
  o.rate_hz = 0;
  EXPECT_THROW(check_tracker_options(o), std::invalid_argument);
  try {
    o.rate_hz = 30;
    o.drop_fraction = 0.9;
    check_tracker_options(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("drop_fraction"), std::string::npos) << e.what();
  }
  o.drop_fraction = 0;
  o.point_set = PointSet::kMarkers;
  EXPECT_THROW(tracked(0, o), std::invalid_argument);
}

}  // namespace
}  // namespace motion::sim
