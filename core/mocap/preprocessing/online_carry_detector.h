// Carries found online in a live stream of frames: the bowl starts and stops
// moving, by the motion window's rules (motion_segments.h: the same speed
// filter, hysteresis thresholds, merge gap and minimum duration), applied to
// frames as they arrive instead of to a whole trial.
//
// Frames are on the canonical 16 markers (markers.h, BOWL last). The speed of
// frame f is computed once frame f + lookahead has arrived (lookahead =
// smoothing + derivative half-widths, 12 frames at 119.88 Hz), so a carry is
// seen with that delay. Where the bowl is occluded its last sample is held
// (the offline window interpolates across the gap; the two agree outside
// gaps); before the bowl's first sample its first position is held back.
//
// Events, in frame order:
//  - kStarted when a carry (a merged segment) reaches min_duration_s;
//  - kEstimate every estimate_interval_s of a started carry (counted from its
//    first frame), with the frames seen so far. One push yields at most one
//    estimate, the newest: the estimates a later one of the same push
//    supersedes are dropped, and so are those of a carry the push finishes
//    (its kFinished has every frame). So a push's work and memory grow with
//    its frames, not with their square, however long it is;
//  - kFinished once no later motion can merge with the carry (merge_gap_s
//    after its last moving frame) or at the end of the stream, with its frames.
// A carry's frames run from pre_roll_s before its first frame (never before
// the previous carry's last frame, nor the stream's first) to the newest
// frame received; classifying them finds the carry as the motion window.
//
// Memory is bounded: the buffer keeps only the frames from the current
// carry's (or the next possible one's) pre-roll on, at most max_buffer_frames
// of them; more throws CarryBufferFull.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/mocap/naming/markers.h"
#include "core/mocap/preprocessing/motion_segments.h"
#include "core/mocap/preprocessing/motion_window.h"
#include "core/mocap/trial.h"

namespace motion {

struct OnlineCarryOptions {
  MotionWindowOptions window;
  double pre_roll_s = 2.0;            // frames kept before a carry's first frame
  double estimate_interval_s = 0.25;  // > 0
  int64_t max_buffer_frames = 120000;
};

struct CarryEvent {
  enum class Kind { kStarted, kEstimate, kFinished };
  Kind kind = Kind::kStarted;
  uint32_t carry_index = 0;      // 0-based, in the order carries start
  int64_t first_frame = 0;       // the carry's first moving frame (stream frame index)
  int64_t last_frame = 0;        // the carry's last moving frame known so far (kFinished: its last)
  int64_t decided_at_frame = 0;  // the newest frame received when the event was found
  Trial frames;                  // kEstimate, kFinished: the carry's frames (see above); first = frames_first
  int64_t frames_first = 0;      // stream index of frames' first frame
};

// The buffer would need more than max_buffer_frames frames.
class CarryBufferFull : public std::length_error {
 public:
  using std::length_error::length_error;
};

// The speed filter for a bowl an object detector tracks (a body tracker's
// BOWL: centimetres of noise per frame where a marker has a millimetre): the
// moving average and the central difference each span at least
// kDetectedBowlSpanS, so a still bowl's speed stays below the stop threshold
// (with 2-4 cm of noise per coordinate at 15-30 Hz); the thresholds, merge gap
// and minimum duration are the window's. Decisions come about kDetectedBowlSpanS
// after the motion they report.
inline constexpr double kDetectedBowlSpanS = 0.7;
MotionWindowOptions detected_bowl_window(MotionWindowOptions window);

class OnlineCarryDetector {
 public:
  // Throws std::invalid_argument for a rate <= 0 or bad options.
  OnlineCarryDetector(double rate_hz, OnlineCarryOptions options = {});

  // Appends frames on the canonical markers (chunk.marker_names == kMarkerNames);
  // returns the events they complete.
  std::vector<CarryEvent> push(const Trial& chunk);
  // The stream has ended: the speeds of the last frames and a carry in progress.
  std::vector<CarryEvent> finish();

  int64_t frames_received() const { return received_; }
  std::size_t buffered_frames() const { return buffer_.size(); }
  double rate_hz() const { return rate_; }

 private:
  using Frame = std::array<double, kMarkerCount * 3>;
  struct Carry {
    MotionSegment span;
    uint32_t index = 0;
    bool started = false;
    int64_t next_estimate_frame = 0;
  };

  void append(const double* frame);
  void process_speed(int64_t frames_known, std::vector<CarryEvent>& out);
  void update_carry(int64_t s, const std::optional<MotionSegment>& ended, std::vector<CarryEvent>& out);
  void close_carry(std::vector<CarryEvent>& out);
  CarryEvent event(CarryEvent::Kind kind, bool with_frames) const;
  void add_frames(CarryEvent& e) const;  // the carry's frames up to e.decided_at_frame
  int64_t context_first(int64_t first) const;
  void trim();

  double rate_;
  OnlineCarryOptions options_;
  SpeedFilter filter_;
  HysteresisSegmenter segmenter_;
  int64_t pre_roll_frames_, estimate_frames_;
  std::deque<Frame> buffer_;  // frames [buffer_base_, received_)
  int64_t buffer_base_ = 0;
  std::deque<std::array<double, 3>> bowl_;  // the bowl's held track, frames [bowl_base_, received_)
  int64_t bowl_base_ = 0;
  std::optional<std::array<double, 3>> last_bowl_;
  int64_t received_ = 0;
  int64_t next_speed_ = 0;                      // the next frame whose speed is computed
  int64_t previous_last_ = -1;                  // the last carry's last moving frame
  std::optional<Carry> carry_;                  // a merged segment in progress (started or not yet long enough)
  std::optional<CarryEvent> pending_estimate_;  // the push's newest estimate of carry_, without frames yet
  uint32_t next_index_ = 0;
  bool finished_ = false;
};

}  // namespace motion
