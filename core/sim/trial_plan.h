// Everything random about one simulated trial, drawn up front: the scene, the
// timeline of the phases, the speed profiles, the grips, the steps, the
// posture key values, the noise stream and the gaps. body_kinematics.h turns
// a plan into marker positions at any time without further randomness.
//
// The study's scene (world frame, z up, metres): two tables 0.75 m high whose
// bowl spots are 1 m apart along x, the first (start) at x = -0.5, the second
// at x = +0.5. The participant stands on the perpendicular bisector, behind
// the tables (y < 0), at a personal distance from both bowl spots, so carrying
// the bowl means turning to the right by roughly 100-130 degrees about a fixed
// pivot with pivot steps. The start orientation (facing the bowl, facing left
// of it, facing right of it) is the initial heading relative to the bowl.
//
// Varied scenes (PlanOptions::scenes, scene_layout.h): the first table as in
// the study, the second anywhere a person could use it: the bowl's end 0.4 to
// 3.0 m from its start, in any direction relative to the direction in which
// the participant faces the first bowl spot, each table 0.55-1.05 m high. An
// end within reach of the pivot is reached by turning about it; otherwise the
// participant walks during the carry from the pivot to a second one in front
// of the end spot, stepping as the pivot moves.
//
// Timeline of a trial:
//   still  |  reach (and turn to the bowl) | load | lift > carry [hand-off] > place |
//   release | return | still
// The bowl moves only between lift start and place end, while at least one
// hand holds it; lift, carry and place overlap (a lift blends into the
// carry), and a carry with a change of grip is two overlapping sub-movements
// with the grip change at the slow-down between them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/random/random.h"
#include "core/sim/participant.h"
#include "core/sim/scene_layout.h"
#include "core/sim/speed_profile.h"
#include "core/sim/study_design.h"

namespace motion::sim {

struct Scene {
  double start_height = 0.75, end_height = 0.75;  // the tables under the two bowl spots
  Eigen::Vector2d pivot{0, 0};                    // where the participant stands and turns at the start
  Eigen::Vector2d pivot_end{0, 0};                // where they stand to put the bowl down (the pivot when within reach)
  Eigen::Vector2d bowl_start{0, 0};               // bowl centre on the first table
  Eigen::Vector2d bowl_end{0, 0};                 // on the second table
  double alpha_start = 0, alpha_end = 0;          // bearings of the bowl spots from the pivot (rad)
  double rho_start = 0, rho_end = 0;              // their distances
  double turn = 0;                                // alpha_end - alpha_start, wrapped (negative: to the right)
  double heading0 = 0;                            // initial facing direction (rad)
  double walk_m() const { return (pivot_end - pivot).norm(); }
};

// One hand's part in the transport: it reaches for the bowl, holds it from
// contact to release and returns to its resting place. Unused hands stay at rest.
struct HandPlan {
  bool used = false;
  double approach_start = 0, contact = 0;  // moving from rest to the grasp point
  double release = 0, retreat_end = 0;     // moving from the grasp point back to rest
  double grasp_angle = 0;  // where on the rim (bowl frame, rad; 0 = far side, +90 deg = participant's left)
  // Progress 0 -> 1 of the approach over [approach_start, contact] and of the
  // retreat over [release, retreat_end]: a primary sub-movement, often with a
  // small corrective one in its deceleration phase.
  MovementProfile approach, retreat;
  double arc_m = 0;        // upward bow of the free hand's path
  double swing_m = 0;      // forward swing of the hand at rest while a foot steps
  bool steadying = false;  // a free hand's brief touch on a one-handed carry, not a grip of the strategy
};

struct FootStep {
  int foot = 0;  // 0 left, 1 right
  double start = 0, end = 0;
  Eigen::Vector2d from{0, 0}, to{0, 0};
  double yaw_from = 0, yaw_to = 0;
  double height = 0;  // swing clearance
};

struct MarkerGap {
  int marker = 0;
  int64_t first_frame = 0;
  int64_t frames = 0;
};

// A labelling fault of the capture system: two markers' samples exchanged
// (kSwap, `other` the second marker), or a ghost sample of `marker` displaced
// by `offset` (kGhost), over [first_frame, first_frame + frames).
struct MarkerGlitch {
  enum class Kind { kSwap, kGhost } kind = Kind::kGhost;
  int marker = 0;
  int other = 0;
  int64_t first_frame = 0;
  int64_t frames = 0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

struct TrialPlan {
  double rate_hz = 119.88;
  int64_t frames = 0;
  Scene scene;

  // Timeline (s).
  double reach_start = 0;  // the first movement
  double lift_start = 0;   // the bowl leaves the table
  double carry_start = 0, carry_end = 0;
  double handoff = -1;    // grip change (strategies C-F, H, I), else -1
  double place_end = 0;   // the bowl is on the second table
  double motion_end = 0;  // everything is still again
  double load_s = 0;      // contact to lift-off (grip and load force build-up)

  // The bowl (a rigid body; frame origin at the bottom centre).
  double bowl_radius = 0, bowl_height = 0;
  double bowl_yaw0 = 0;                // yaw of the bowl frame on the first table (x away from the participant)
  double marker_angle = 0;             // the bowl marker on the rim (bowl frame, rad)
  double lift_height = 0;              // how high it is lifted
  double closeness = 0;                // how much nearer the pivot it comes mid-carry
  double tilt = 0;                     // peak tilt during the carry (rad)
  double tilt_axis_angle = 0;          // horizontal tilt axis in the bowl frame
  MovementProfile lift, carry, place;  // each rises 0 -> 1

  // The body.
  MovementProfile trunk_turn;    // 0 -> 1: turning the trunk from heading0 to the bowl
  MovementProfile pelvis_turn;   // 0 -> 1 share of that turn done by the pelvis
  MovementProfile pelvis_carry;  // 0 -> 1: pelvis from its grasp heading to facing the second table
  double pelvis_share = 0.5;
  MovementProfile head_turn, head_carry;  // gaze: leads trunk_turn and carry
  MovementProfile grip_state;             // -1 left hand only, +1 right hand only, 0 both or none
  double grip_yaw = 0;      // trunk yaw per unit of grip_state (rad): the holding shoulder turns to the bowl
  double grip_lean = 0;     // lateral trunk lean away from a one-handed load, per unit (rad)
  double flexion0 = 0;      // upright trunk flexion (rad)
  MovementProfile flexion;  // added to flexion0 (rad)
  double head_pitch0 = 0;
  MovementProfile head_pitch;     // added to head_pitch0 (rad, positive = looking down)
  std::array<HandPlan, 2> hands;  // [left, right]
  std::array<Eigen::Vector2d, 2> foot_start;
  std::array<double, 2> foot_yaw_start{};
  std::vector<FootStep> steps;  // in time order, never two at once
  double sway_m = 0;
  std::array<double, 4> sway_phase{};  // frequencies (Hz) and phases of the two sway axes
  double soft_tissue_m = 0;            // shoulder marker shift at full arm elevation

  // The strategy as an annotator recorded it (annotation.h); the condition's
  // strategy is the one performed.
  Strategy annotated_strategy = Strategy::kG;

  // Recording.
  uint64_t noise_seed = 0;
  std::vector<MarkerGap> gaps;
  std::vector<MarkerGlitch> glitches;
};

struct PlanOptions {
  double rate_hz = 119.88;
  double gap_trial_fraction = 0.35;       // share of trials with 1-3 short gaps anywhere
  double grasp_gap_rate = 0.3;            // chance of a gap on a hand or the bowl at each grasp and release
  double long_gap_trial_fraction = 0.05;  // share of trials with a long (0.2-0.5 s) gap at grasp or release
  double glitch_trial_fraction = 0.04;    // share of trials with a marker swap or ghost sample
  CueSwitches cues;                       // which label effects are simulated
  double label_noise = 0.05;              // annotation.h: random neighbouring labels
  double ambiguous_label_rate = 0.4;      // annotation.h: ambiguous trials annotated as they look
  SceneOptions scenes;                    // the study's layout, or varied scenes (scene_layout.h)
};

TrialPlan plan_trial(const Participant& participant, const TrialCondition& condition, RandomStream& rng,
                     const PlanOptions& options = {});

}  // namespace motion::sim
