// The online carry detector against the offline motion window: same carries
// (frame for frame on gap-free trials) whatever the chunking, several carries
// in one stream, estimates, the end of the stream, and the buffer bound.
#include "core/mocap/preprocessing/online_carry_detector.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/mocap/dataset/synthetic_carry.h"

namespace motion {
namespace {

using Kind = CarryEvent::Kind;

Trial carry(uint64_t seed, double duration_s = 5.0, double move_start_s = 1.0, double move_end_s = 3.5) {
  SyntheticCarryOptions o;
  o.seed = seed;
  o.duration_s = duration_s;
  o.move_start_s = move_start_s;
  o.move_end_s = move_end_s;
  return make_synthetic_carry(o);
}

// Frames [first, first + count) of a trial.
Trial slice(const Trial& t, int64_t first, int64_t count) {
  Trial s = Trial::empty(t.marker_names, count, t.frame_rate_hz);
  const auto width = static_cast<std::ptrdiff_t>(t.markers() * 3);
  std::copy(t.positions.begin() + first * width, t.positions.begin() + (first + count) * width, s.positions.begin());
  return s;
}

// b appended to a, so the stream holds both carries.
Trial concatenate(const Trial& a, const Trial& b) {
  Trial t = a;
  t.frames += b.frames;
  t.positions.insert(t.positions.end(), b.positions.begin(), b.positions.end());
  return t;
}

std::vector<CarryEvent> stream(const Trial& t, int64_t chunk, OnlineCarryOptions options = {}) {
  OnlineCarryDetector detector(t.frame_rate_hz, options);
  std::vector<CarryEvent> events;
  for (int64_t f = 0; f < t.frames; f += chunk) {
    for (auto& e : detector.push(slice(t, f, std::min(chunk, t.frames - f)))) events.push_back(std::move(e));
  }
  for (auto& e : detector.finish()) events.push_back(std::move(e));
  return events;
}

std::vector<CarryEvent> of_kind(const std::vector<CarryEvent>& events, Kind kind) {
  std::vector<CarryEvent> out;
  for (const auto& e : events)
    if (e.kind == kind) out.push_back(e);
  return out;
}

TEST(OnlineCarryDetectorTest, FindsTheMotionWindowWhateverTheChunking) {
  // A still tail long enough for the merge gap, so the carry finishes before the stream ends.
  const Trial t = carry(3, 6.0);
  const MotionWindow w = motion_window(t);
  for (int64_t chunk : {1, 7, 120, 100000}) {
    const std::vector<CarryEvent> events = stream(t, chunk);
    const auto finished = of_kind(events, Kind::kFinished);
    ASSERT_EQ(finished.size(), 1u) << chunk;
    EXPECT_EQ(finished[0].first_frame, w.first_frame) << chunk;
    EXPECT_EQ(finished[0].last_frame, w.last_frame) << chunk;
    EXPECT_LT(finished[0].decided_at_frame, t.frames - 1) << "decided before the stream's end";
    ASSERT_EQ(of_kind(events, Kind::kStarted).size(), 1u);
    EXPECT_EQ(events.front().kind, Kind::kStarted);
    EXPECT_EQ(events.back().kind, Kind::kFinished);
  }
}

TEST(OnlineCarryDetectorTest, CarryFramesGiveTheSameWindowOffline) {
  const Trial t = carry(5, 8.0, 3.0, 5.5);
  const auto finished = of_kind(stream(t, 33), Kind::kFinished);
  ASSERT_EQ(finished.size(), 1u);
  const CarryEvent& e = finished[0];
  EXPECT_EQ(e.frames.frames, e.decided_at_frame - e.frames_first + 1);
  const MotionWindow w = motion_window(e.frames);
  EXPECT_EQ(w.first_frame + e.frames_first, e.first_frame);
  EXPECT_EQ(w.last_frame + e.frames_first, e.last_frame);
  EXPECT_EQ(e.frames_first, e.first_frame - std::llround(2.0 * t.frame_rate_hz));  // the pre-roll
}

TEST(OnlineCarryDetectorTest, SeveralCarriesInOrderWithIndices) {
  const Trial t = concatenate(concatenate(carry(1, 6.0), carry(2, 6.0, 1.5, 4.0)), carry(3, 6.0));
  const std::vector<CarryEvent> events = stream(t, 50);
  const auto finished = of_kind(events, Kind::kFinished);
  ASSERT_EQ(finished.size(), 3u);
  for (uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(finished[i].carry_index, i);
    const MotionWindow w = motion_window(finished[i].frames);
    EXPECT_EQ(w.first_frame + finished[i].frames_first, finished[i].first_frame);
    EXPECT_EQ(w.last_frame + finished[i].frames_first, finished[i].last_frame);
  }
  // The second carry's pre-roll starts after the first carry's last frame.
  EXPECT_GT(finished[1].frames_first, finished[0].last_frame);
  // Started, estimates, finished: per carry in order, carries one after the other.
  uint32_t current = 0;
  Kind previous = Kind::kFinished;
  for (const CarryEvent& e : events) {
    if (e.kind == Kind::kStarted) {
      EXPECT_EQ(previous, Kind::kFinished);
      current = e.carry_index;
    } else {
      EXPECT_EQ(e.carry_index, current);
      EXPECT_NE(previous, Kind::kFinished);
    }
    previous = e.kind;
  }
}

TEST(OnlineCarryDetectorTest, EstimatesEveryIntervalOfTheCarry) {
  const Trial t = carry(4, 6.0);
  OnlineCarryOptions o;
  o.estimate_interval_s = 0.5;
  const std::vector<CarryEvent> events = stream(t, 10, o);
  const auto estimates = of_kind(events, Kind::kEstimate);
  const auto finished = of_kind(events, Kind::kFinished);
  ASSERT_EQ(finished.size(), 1u);
  const double carry_s = static_cast<double>(finished[0].last_frame - finished[0].first_frame) / t.frame_rate_hz;
  // The first estimate comes when the carry has started (0.3 s in), then one per 0.5 s.
  EXPECT_NEAR(static_cast<double>(estimates.size()), carry_s / 0.5, 1.0);
  for (std::size_t i = 1; i < estimates.size(); ++i) {
    EXPECT_NEAR(static_cast<double>(estimates[i].decided_at_frame - estimates[i - 1].decided_at_frame),
                0.5 * t.frame_rate_hz, 1.0);
    EXPECT_GT(estimates[i].frames.frames, estimates[i - 1].frames.frames);
  }
}

TEST(OnlineCarryDetectorTest, OnePushYieldsAtMostTheNewestEstimate) {
  const Trial t = carry(4, 6.0);
  OnlineCarryOptions o;
  o.estimate_interval_s = 0.05;
  // The whole carry in one push: its finished event supersedes every estimate.
  OnlineCarryDetector whole(t.frame_rate_hz, o);
  const std::vector<CarryEvent> all = whole.push(t);
  EXPECT_EQ(of_kind(all, Kind::kEstimate).size(), 0u);
  EXPECT_EQ(of_kind(all, Kind::kFinished).size(), 1u);
  // Cut mid-carry: one estimate, of the newest frames, equal to the one frame-by-frame pushes end with.
  const Trial cut = slice(t, 0, std::llround(2.5 * t.frame_rate_hz));
  OnlineCarryDetector once(t.frame_rate_hz, o);
  const auto estimates = of_kind(once.push(cut), Kind::kEstimate);
  ASSERT_EQ(estimates.size(), 1u);
  const auto per_frame = of_kind(stream(cut, 1, o), Kind::kEstimate);
  ASSERT_GT(per_frame.size(), 10u);
  EXPECT_EQ(estimates[0].decided_at_frame, per_frame.back().decided_at_frame);
  EXPECT_EQ(estimates[0].frames_first, per_frame.back().frames_first);
  EXPECT_EQ(estimates[0].frames.positions, per_frame.back().frames.positions);
}

TEST(OnlineCarryDetectorTest, TheStreamEndingMidCarryFinishesIt) {
  const Trial t = carry(6);
  const Trial cut = slice(t, 0, std::llround(2.5 * t.frame_rate_hz));
  const auto finished = of_kind(stream(cut, 64), Kind::kFinished);
  ASSERT_EQ(finished.size(), 1u);
  EXPECT_EQ(finished[0].last_frame, cut.frames - 1);
  EXPECT_EQ(finished[0].first_frame, motion_window(cut).first_frame);
}

TEST(OnlineCarryDetectorTest, ABumpShorterThanTheMinimumIsNoCarry) {
  Trial t = carry(7, 8.0, 30.0, 31.0);                                      // still throughout
  for (int64_t f = 300; f < 303; ++f) t.at(f, kMarkerCount - 1, 0) += 0.3;  // a 25 ms glitch of the bowl
  std::string why;
  EXPECT_FALSE(find_motion_window(t, {}, &why));
  EXPECT_NE(why.find("at most"), std::string::npos) << why;  // seen as motion, too short
  EXPECT_TRUE(stream(t, 16).empty());
}

TEST(OnlineCarryDetectorTest, IdleFramesAreNotKept) {
  const Trial still = slice(carry(8, 20.0, 30.0, 31.0), 0, 2000);  // the motion is after the end
  OnlineCarryDetector detector(still.frame_rate_hz);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(detector.push(still).empty());
  EXPECT_EQ(detector.frames_received(), 10000);
  EXPECT_LE(detector.buffered_frames(), static_cast<std::size_t>(std::llround(2.0 * still.frame_rate_hz) + 20));
}

TEST(OnlineCarryDetectorTest, ACarryLongerThanTheBufferThrows) {
  OnlineCarryOptions o;
  o.max_buffer_frames = 400;  // 3.3 s at 119.88 Hz: the 2 s pre-roll and 1.3 s of carry
  OnlineCarryDetector detector(119.88, o);
  const Trial t = carry(9, 8.0, 1.0, 7.0);
  EXPECT_THROW(detector.push(t), CarryBufferFull);
}

TEST(OnlineCarryDetectorTest, RefusesBadOptionsAndForeignMarkers) {
  EXPECT_THROW(OnlineCarryDetector(0.0), std::invalid_argument);
  OnlineCarryOptions o;
  o.estimate_interval_s = 0;
  EXPECT_THROW(OnlineCarryDetector(100.0, o), std::invalid_argument);
  OnlineCarryDetector detector(100.0);
  EXPECT_THROW(detector.push(Trial::empty({"LFHD"}, 3, 100.0)), std::invalid_argument);
}

}  // namespace
}  // namespace motion
