// A simulated participant: body size and segment proportions, where the 15
// body markers sit on the segments, handedness, a personal motor style and
// personal strategy preferences.
//
// Proportions follow the standard anthropometric table of segment lengths as
// fractions of stature H (Drillis & Contini 1966, "Body segment parameters",
// NYU report 1166-03; reproduced in Winter, "Biomechanics and Motor Control of
// Human Movement", fig. 4.1): shoulder (acromion) height 0.818 H, hip
// (greater trochanter) height 0.530 H, chin 0.870 H, eye 0.936 H, wrist
// 0.485 H, upper arm 0.186 H, forearm 0.146 H, hand 0.108 H, foot length
// 0.152 H, ankle height 0.039 H, hip width 0.191 H. Each fraction gets a
// personal deviation (sd 1-2 % for heights and segment lengths, 4-12 % for
// widths and marker offsets), so proportions differ a little between people
// of the same stature. Stature: mean 1.72 m, sd 0.09 m, within 1.55-1.90 m.
//
// The motor style (tempo, speed-profile shape, trunk flexion, stepping) and
// the strategy preferences are the between-person differences of the model;
// the tempo (sd ~11 %) is deliberately larger than any weight effect.
//
// Frames: every segment frame has x forward, y to the person's left, z up.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/sim/label_effects.h"

namespace motion::sim {

enum class Hand { kLeft = 0, kRight = 1 };
inline Hand other(Hand h) { return h == Hand::kLeft ? Hand::kRight : Hand::kLeft; }

// Lengths in metres. Heights are above the floor for upright standing.
struct Anthropometry {
  double stature = 1.72;
  double shoulder_height = 0;  // acromion, 0.818 H
  double hip_height = 0;       // hip joint / greater trochanter, 0.530 H: origin of the pelvis frame
  double lumbar_height = 0;    // the trunk's flexion / rotation centre (L3-L5), ~0.60 H
  double c7_height = 0;        // spinous process of C7 (cervicale), ~0.845 H: at the base of the neck,
                               // between the shoulders and a few cm above the acromion markers
  double neck_height = 0;      // head-on-neck rotation centre, ~0.87 H (chin level)
  double shoulder_width = 0;   // between the acromion markers, ~0.23 H (biacromial breadth; Winter's
                               // "shoulder width" 0.259 H is the wider deltoid breadth)
  double c7_depth = 0;         // C7 behind the line between the acromia, ~0.035 H
  double arm_reach = 0;        // shoulder to the back-of-hand marker, arm straight: 0.186 H + 0.146 H + 0.04 H
  double hand_drop = 0;        // shoulder to the hanging hand marker, ~0.36 H (marker ~0.45 H above floor)
  double asis_width = 0;       // between the ASIS markers, ~0.135 H
  double psis_width = 0;       // between the PSIS markers, ~0.05 H
  double asis_forward = 0;     // ASIS in front of the hip joint centre, ~0.04 H
  double psis_back = 0;        // PSIS behind it, ~0.055 H
  double asis_up = 0;          // ASIS above the hip joint centre, ~0.035 H
  double psis_up = 0;          // PSIS above it, ~0.05 H
  double toe_forward = 0;      // toe marker in front of the ankle, ~0.70 of foot length 0.152 H
  double toe_height = 0;       // toe marker above the floor (on the shoe), ~0.02 H
  double stance_width = 0;     // between the feet (ankle centres), ~0.11 H
  double head_front = 0;       // front head markers ahead of the neck centre, ~0.055 H
  double head_back = 0;        // back head markers behind it, ~0.055 H
  double head_half_width = 0;  // lateral offset of the head markers, ~0.035 H
  double head_up = 0;          // head markers above the neck centre, ~0.085 H (eye 0.936 H, top 1.0 H)
};

// How this person moves. Multipliers are 1 for the average person.
struct MotorStyle {
  double tempo = 1.0;            // duration multiplier of all movements (between-person sd ~11 %)
  double time_to_peak = 0.40;    // mean time to peak speed / duration of a movement
  double sharpness = 4.5;        // mean beta-bell sharpness (4 = minimum jerk)
  double reach_flexion_deg = 8;  // trunk flexion added to what the reach needs, at grasp and place
  double carry_flexion_deg = 10;
  double pelvis_turn_share = 0.5;        // share of the turn towards the bowl done with the pelvis and feet
  double step_turn_deg = 45;             // largest pelvis rotation per pivot step
  double step_duration_s = 0.45;         // swing time of a step
  bool lead_with_turn_side_foot = true;  // first step with the foot on the side of the turn
  double stand_distance = 0.33;          // preferred distance pivot to bowl, as a fraction of H
  double lift_height_m = 0.12;           // how high the bowl is lifted off the table
  double carry_radius = 0.18;            // bowl centre to pivot mid-carry, as a fraction of H (+ half the bowl radius)
  double head_lead_s = 0.20;             // gaze / head leads the trunk in turning
  double head_pitch_down_deg = 25;       // looking down at the bowl when reaching and placing
  double sway_m = 0.002;                 // postural sway amplitude in quiet standing
  double hand_arc_m = 0.04;              // how far reach paths bow upwards
  double arm_swing_m = 0.02;             // free hand's forward swing during a step
  double bowl_watch = 0.0;               // logit of watching the bowl (not the target) during a carry
  double steadying_rate = 0.15;          // chance the free hand steadies a one-handed carry
  double handoff_to_dominant = 0.35;     // where in the carry a hand-off into the dominant hand happens
  double handoff_to_other = 0.8;         // and one into the other hand (people keep it in the dominant one)
  double soft_tissue_m = 0.025;          // shoulder marker shift at full arm elevation
  double joint_hold_s = 0.3;             // extra time both hands may hold the bowl in a hand-off (x tempo)
  double partial_bimanual_rate = 0.2;    // chance a bimanual carry's helping hand holds only mid-carry
};

// Personal random effects of the strategy model (logit units).
struct StrategyPreference {
  double bimanual = 0;   // added to the bimanual share of a strategy
  double handoff = 0;    // added to hand-off strategies (C, D)
  double dominance = 0;  // extra preference for lifting with the dominant hand
};

struct Participant {
  int index = 0;
  std::string id;  // "P01"
  Hand dominant_hand = Hand::kRight;
  Anthropometry body;
  MotorStyle style;
  StrategyPreference preference;
  CueExpression cues;  // how strongly this person shows each label effect (label_effects.h)
};

// Participant `index` (0-based, id "P%02d" of index + 1) of the corpus with
// this seed; its draws come from its own stream, so participant k does not
// depend on how many participants there are.
Participant make_participant(uint64_t seed, int index, Hand dominant_hand);

// `count` participants. Exactly floor(0.1 count + u) of them
// (u uniform) are left-handed, chosen at random, so the expected share is the
// population's ~10 % (Papadatou-Pastou et al. 2020, Psychol Bull 146(6):481-524:
// 10.6 %) without a 13-person corpus ending up with none or four.
std::vector<Participant> make_participants(uint64_t seed, int count);

// Anthropometry of stature H with the table's mean proportions (no personal deviation).
Anthropometry mean_anthropometry(double stature);

}  // namespace motion::sim
