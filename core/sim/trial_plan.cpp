#include "core/sim/trial_plan.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/sim/annotation.h"
#include "core/sim/body_kinematics.h"
#include "core/sim/recording_faults.h"

// Label effects (the cues of label_effects.h). Each is the average person's
// effect; label_effects.h scales it per person (some near zero, a few
// reversed) and per trial, so no cue separates the labels by itself:
//  - Weight. Heavier objects are transported more slowly and the phase
//    between contact and lift-off, in which grip and load forces build up,
//    lasts longer (Johansson & Westling 1988, Exp Brain Res 71:59-71; Gordon,
//    Westling, Cole & Johansson 1993, J Neurophysiol 69(6):1789-1796). Reach
//    kinematics change little, the movements after contact are slower for
//    heavier objects (Weir, MacKenzie, Marteniuk, Cargoe & Frazer 1991, J Mot
//    Behav 23(3):192-204; Eastough & Edwards 2007, Exp Brain Res
//    176(1):193-198). Here (weight-tempo): +7 % transport duration per kg,
//    lift +10 % more per kg; (weight-load) loading phase +0.10 s per kg;
//    (weight-posture) +2 deg trunk flexion per kg, held 2 cm per kg closer,
//    1.5 deg per kg lateral lean: modelling assumptions. The effects follow
//    the weight as the person feels it: the true weight plus a trial's
//    misjudgement (sd 0.2 kg), so neighbouring weights overlap.
//  - Balance. Carrying an object with internal dynamics (a cup of coffee, a
//    ball in a cup) makes people move more slowly and more smoothly, keeping
//    the object level (Nagengast, Braun & Wolpert 2009, PLoS Comput Biol
//    5(6):e1000419; Hasson, Shen & Sternad 2012, J Neurophysiol
//    108(5):1349-1365). Here: (balance-tempo) lift, carry and place 25 %
//    slower, their speed profiles more symmetric and less peaked;
//    (balance-lift) a 30 % lower lift, a longer placing and release;
//    (balance-tilt) the bowl's tilt reduced by 85 %; (balance-gaze)
//    the eyes stay on the bowl more often during the carry (stochastic
//    fixations, overlapping between the conditions); (balance-steadying) the
//    free hand touches a one-handed balanced carry more often.
//  - Size. Reaching obeys Fitts' law (Fitts 1954, J Exp Psychol 47(6):381-391):
//    movement time a + b log2(2D/W), the rim region that affords a grip, W,
//    growing with the bowl; smaller targets also peak earlier (a longer
//    deceleration phase, Marteniuk, MacKenzie, Jeannerod, Athenes & Dugas
//    1987, Can J Psychol 41(3):365-378), as does placing.
//  - Strategy: which hands move, when; a change of grip splits the carry into
//    two overlapping sub-movements with the hand-off in the slow-down, early
//    when the dominant hand takes over and late when it gives the bowl away
//    (personal means, trial spread). (strategy-posture) the trunk turns
//    towards and leans away from a one-handed load.
//  - Orientation: the initial heading is 45 deg off the bowl for "left" and
//    "right"; the reach then includes a turn (+4 ms per degree) and, when the
//    pelvis turns by more than 10 deg, two pivot steps.

namespace motion::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double wrap_angle(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a < -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

Eigen::Vector2d foot_nominal(const Eigen::Vector2d& pivot, const Anthropometry& b, int foot, double pelvis_yaw) {
  const double side = foot == 0 ? 0.5 : -0.5;
  return pivot + side * b.stance_width * Eigen::Vector2d(-std::sin(pelvis_yaw), std::cos(pelvis_yaw));
}

constexpr double kToeOut = 6.0 * kDeg;
double foot_yaw(int foot, double pelvis_yaw) { return pelvis_yaw + (foot == 0 ? kToeOut : -kToeOut); }

// What the stages of one plan share: the inputs, the trial's cue sizes and
// the times that later stages build on.
struct PlanContext {
  const Participant& participant;
  const TrialCondition& condition;
  const PlanOptions& options;
  RandomStream& rng;
  TrialPlan& plan;
  const MotorStyle& st;
  const Anthropometry& body;
  GripPlan grip;
  std::array<bool, 2> in_first{}, in_second{};
  TrialCues cues;
  double kg = 0, felt_kg = 0;  // true weight, and as this trial's effects see it
  bool balanced = false;
  double balance_tempo = 0;  // 0 unbalanced, the trial's balance-tempo cue size when balanced
  double diameter = 0;
  double tempo = 1, transport = 1;
  double offset = 0;  // initial heading off the bowl (rad)
  double reach_time = 0, reach_ttp_shift = 0;
  double first_contact = 1e9;
  double carry_time = 0, place_start = 0, release = 0;
  double last_retreat = 0, return_time = 0;
  double carry_mid = 0;
  bool partial_bimanual = false;  // a G carry whose helping hand held only mid-carry

  PlanContext(const Participant& p, const TrialCondition& c, const PlanOptions& o, RandomStream& r, TrialPlan& tp)
      : participant(p), condition(c), options(o), rng(r), plan(tp), st(p.style), body(p.body) {}
  double cue(Cue c) const { return cues[c]; }
  double balanced_cue(Cue c) const { return balanced ? cues[c] : 0.0; }
};

// Speed profile of one movement: the person's mean time to peak and
// sharpness with a trial-to-trial spread; movements of the balanced bowl
// are more symmetric and less peaked.
BetaBell bell(PlanContext& cx, double ttp_shift, double sharpness_shift, bool moves_bowl) {
  double ttp = cx.st.time_to_peak + ttp_shift + cx.rng.normal(0.0, 0.07);
  double k = cx.st.sharpness + sharpness_shift + cx.rng.normal(0.0, 0.6);
  if (moves_bowl) {
    ttp += 0.4 * cx.balance_tempo * (0.5 - ttp);
    k -= 0.4 * cx.balance_tempo;
  }
  return BetaBell::from_shape(std::clamp(ttp, 0.22, 0.65), std::clamp(k, 3.0, 7.5));
}

// A free hand movement over [start, end]: a primary sub-movement and, in
// 75 % of them, a small corrective one (5-25 % of the distance) starting in
// the primary's deceleration phase, as in the stochastic optimised
// sub-movement model of aimed movements (Meyer, Abrams, Kornblum, Wright &
// Smith 1988, Psychol Rev 95(3):340-370). It lengthens the low-speed tail:
// earlier relative peaks and higher peak / mean speed, as in real reaches.
MovementProfile hand_movement(PlanContext& cx, double start, double end, double ttp_shift) {
  MovementProfile m;
  const double total = end - start;
  if (cx.rng.bernoulli(0.75)) {
    const double c = cx.rng.uniform(0.05, 0.25);
    const double a = cx.rng.uniform(0.60, 0.90), b = cx.rng.uniform(0.35, 0.60);
    const double primary = total / std::max(1.0, a + b);
    m.add(start, primary, 1.0 - c, bell(cx, ttp_shift, 0.0, false));
    m.add(start + a * primary, end - (start + a * primary), c, bell(cx, 0.0, 0.0, false));
  } else {
    m.add(start, total, 1.0, bell(cx, ttp_shift, 0.0, false));
  }
  return m;
}

// Durations: the person's tempo with a trial-to-trial spread of 10 %, and the
// object's effects on everything done while holding it.
void plan_tempo(PlanContext& cx) {
  cx.kg = cx.condition.weight_kg();
  cx.felt_kg = cx.kg + cx.rng.normal(0.0, 0.2);
  cx.balanced = cx.condition.balanced;
  cx.diameter = cx.condition.bowl_diameter_m();
  cx.grip = grip_plan(cx.condition.strategy);
  cx.in_first = {cx.grip.first.left, cx.grip.first.right};
  cx.in_second = {cx.grip.second.left, cx.grip.second.right};
  cx.cues = draw_trial_cues(cx.participant.cues, cx.options.cues, cx.rng);
  cx.balance_tempo = cx.balanced_cue(Cue::kBalanceTempo);
  cx.tempo = cx.st.tempo * cx.rng.log_normal_factor(0.10);
  const double weight_factor = std::max(0.8, 1.0 + 0.07 * cx.cue(Cue::kWeightTempo) * (cx.felt_kg - 0.64));
  const double balance_factor = std::max(0.85, 1.0 + 0.25 * cx.balance_tempo);
  cx.transport = cx.tempo * weight_factor * balance_factor;
}

// A varied layout (scene_layout.h): the end spot at the layout's distance and
// bearing from the start spot; when it is not within a comfortable reach of
// the pivot (0.45-0.85 m), the participant puts the bowl down standing at
// their personal distance `rho` from it, on the line from the pivot.
void place_varied_end(Scene& sc, const SceneLayout& layout, double rho) {
  sc.start_height = layout.start_height_m;
  sc.end_height = layout.end_height_m;
  const Eigen::Vector2d u = (sc.bowl_start - sc.pivot).normalized();
  const double c = std::cos(layout.bearing_rad), s = std::sin(layout.bearing_rad);
  sc.bowl_end = sc.bowl_start + layout.distance_m * Eigen::Vector2d(c * u.x() - s * u.y(), s * u.x() + c * u.y());
  const Eigen::Vector2d from_end = sc.pivot - sc.bowl_end;
  const double reach = from_end.norm();
  if (reach >= 0.45 && reach <= 0.85) return;
  const Eigen::Vector2d away = reach > 1e-6 ? Eigen::Vector2d(from_end / reach) : Eigen::Vector2d(-u);
  sc.pivot_end = sc.bowl_end + rho * away;
}

void plan_scene(PlanContext& cx) {
  RandomStream& rng = cx.rng;
  Scene& sc = cx.plan.scene;
  sc.start_height = sc.end_height = 0.75;
  sc.bowl_start = Eigen::Vector2d(-0.5 + rng.normal(0.0, 0.01), rng.normal(0.0, 0.01));
  sc.bowl_end = Eigen::Vector2d(0.5 + rng.normal(0.0, 0.01), rng.normal(0.0, 0.01));
  const double rho =
      std::clamp(cx.st.stand_distance * cx.body.stature + 0.125 * cx.diameter + rng.normal(0.0, 0.015), 0.56, 0.80);
  sc.pivot = Eigen::Vector2d(rng.normal(0.0, 0.02), -std::sqrt(rho * rho - 0.25));
  sc.pivot_end = sc.pivot;
  const SceneLayout layout = draw_scene_layout(cx.condition.seed, cx.options.scenes);
  if (!layout.study) place_varied_end(sc, layout, rho);
  const Eigen::Vector2d to_start = sc.bowl_start - sc.pivot, to_end = sc.bowl_end - sc.pivot_end;
  sc.alpha_start = std::atan2(to_start.y(), to_start.x());
  sc.alpha_end = std::atan2(to_end.y(), to_end.x());
  sc.rho_start = to_start.norm();
  sc.rho_end = to_end.norm();
  sc.turn = wrap_angle(sc.alpha_end - sc.alpha_start);
  const double orientation_offset[3] = {0.0, 45.0 * kDeg, -45.0 * kDeg};
  cx.offset = orientation_offset[static_cast<int>(cx.condition.orientation)] + rng.normal(0.0, 4.0 * kDeg);
  sc.heading0 = sc.alpha_start + cx.offset;
}

// The bowl: its size, where its marker sits, how high it is lifted and how
// near the body it is carried (elbows flexed).
void plan_bowl(PlanContext& cx) {
  TrialPlan& plan = cx.plan;
  const Scene& sc = plan.scene;
  plan.bowl_radius = 0.5 * cx.diameter;
  plan.bowl_height = cx.condition.bowl_height_m();
  plan.bowl_yaw0 = sc.alpha_start;
  plan.marker_angle = cx.rng.uniform(-70.0, 70.0) * kDeg;
  const double lower = std::clamp(1.0 - 0.3 * cx.balanced_cue(Cue::kBalanceLift), 0.5, 1.3);
  plan.lift_height = cx.st.lift_height_m * lower * cx.rng.log_normal_factor(0.15);
  const double carry_radius = cx.st.carry_radius * cx.body.stature + 0.5 * plan.bowl_radius -
                              0.02 * cx.cue(Cue::kWeightPosture) * (cx.felt_kg - 1.14);
  plan.closeness = std::clamp(0.5 * (sc.rho_start + sc.rho_end) - carry_radius + cx.rng.normal(0.0, 0.01), 0.0, 0.35);
}

// The reach of the hands that lift the bowl, from the first movement to contact.
void plan_reach(PlanContext& cx) {
  TrialPlan& plan = cx.plan;
  double t = cx.rng.uniform(0.55, 1.0);  // standing still
  plan.reach_start = t;
  const double fitts_id = std::log2(2.0 * 0.45 / (0.03 + 0.25 * cx.diameter));
  cx.reach_time = cx.tempo * (0.60 + 0.15 * fitts_id) * (cx.grip.first.bimanual() ? 1.05 : 1.0) +
                  0.004 * std::abs(cx.offset) / kDeg;
  cx.reach_ttp_shift = -0.04 * (0.24 - cx.diameter) / 0.12;  // small targets: longer deceleration
  double last_contact = t;
  for (std::size_t h = 0; h < 2; ++h) {
    if (!cx.in_first[h]) continue;
    HandPlan& hp = plan.hands[h];
    hp.used = true;
    hp.approach_start = t + (cx.grip.first.bimanual() ? cx.rng.uniform(0.0, 0.06) : 0.0);
    hp.contact = hp.approach_start + cx.reach_time * cx.rng.log_normal_factor(0.04);
    hp.approach = hand_movement(cx, hp.approach_start, hp.contact, cx.reach_ttp_shift);
    last_contact = std::max(last_contact, hp.contact);
    cx.first_contact = std::min(cx.first_contact, hp.contact);
  }
  const double load = 0.12 + std::max(0.0, 0.10 * cx.cue(Cue::kWeightLoad) * cx.felt_kg);
  plan.load_s = load * std::sqrt(cx.tempo) * cx.rng.log_normal_factor(0.15) + (cx.grip.first.bimanual() ? 0.04 : 0.0);
  plan.lift_start = last_contact + plan.load_s;
}

// Where in the carry (0-1) the hand-off happens: early when the dominant hand
// takes the bowl over, late when it gives it away.
double handoff_fraction(PlanContext& cx) {
  const bool right_receives = cx.grip.second.right && !cx.grip.first.right;
  const bool left_receives = cx.grip.second.left && !cx.grip.first.left;
  const Hand dominant = cx.participant.dominant_hand;
  const bool dominant_receives =
      (dominant == Hand::kRight && right_receives) || (dominant == Hand::kLeft && left_receives);
  const double mean = dominant_receives ? cx.st.handoff_to_dominant : cx.st.handoff_to_other;
  return std::clamp(mean + cx.rng.normal(0.0, 0.06), 0.12, 0.85);
}

// Steps of at most kWalkStride of pivot travel each.
constexpr double kWalkStride = 0.45;
int walk_steps(const Scene& sc) { return static_cast<int>(std::ceil(sc.walk_m() / kWalkStride)); }

// Walking from the pivot to the end pivot adds to the carry the time of its
// steps, slowed like the rest of the transport by the weight and the balance.
double walk_time(const PlanContext& cx) {
  const int steps = walk_steps(cx.plan.scene);
  if (steps == 0) return 0.0;
  const double step = cx.st.step_duration_s * std::sqrt(cx.tempo) + 0.08;
  return steps * step * cx.transport / cx.tempo;
}

// Lift, carry (one movement, or two overlapping ones around a hand-off, or
// with a hesitation) and place: the bowl's timeline.
void plan_transport(PlanContext& cx) {
  TrialPlan& plan = cx.plan;
  const double kg_shift = 1.0 + 0.10 * cx.cue(Cue::kWeightTempo) * (cx.felt_kg - 0.64);
  const double lift_time = 0.50 * cx.transport * std::max(0.8, kg_shift) * cx.rng.log_normal_factor(0.06);
  plan.lift.add(plan.lift_start, lift_time, 1.0, bell(cx, 0.05, 0.0, true));
  plan.carry_start = plan.lift_start + 0.30 * lift_time;
  // Now and then a person slows down mid-carry (re-adjusting the grip, checking the target).
  const double hesitation = cx.rng.bernoulli(0.25) ? cx.rng.uniform(0.3, 1.2) * cx.tempo : 0.0;
  cx.carry_time = cx.transport * (1.0 + 0.6 * std::abs(plan.scene.turn)) * cx.rng.log_normal_factor(0.08) +
                  (cx.grip.changes() ? 0.25 * cx.tempo : 0.0) + hesitation + walk_time(cx);
  const double T = cx.carry_time;
  if (cx.grip.changes()) {
    const double h = handoff_fraction(cx);
    const double fraction = std::clamp(h + 0.05 + cx.rng.normal(0.0, 0.05), 0.1, 0.9);
    const double second_start = plan.carry_start + h * T;
    plan.carry.add(plan.carry_start, (h + 0.15) * T, fraction, bell(cx, 0.0, 0.3, true));
    plan.carry.add(second_start, (1.0 - h) * T, 1.0 - fraction, bell(cx, 0.0, 0.3, true));
    plan.handoff = second_start + 0.075 * T;
  } else if (hesitation > 0) {
    const double h = cx.rng.uniform(0.35, 0.65);
    plan.carry.add(plan.carry_start, (h + 0.2) * T, h, bell(cx, 0.0, 0.3, true));
    plan.carry.add(plan.carry_start + h * T, (1.0 - h) * T, 1.0 - h, bell(cx, 0.0, 0.3, true));
  } else {
    plan.carry.add(plan.carry_start, T, 1.0, bell(cx, 0.0, 0.0, true));
  }
  plan.carry_end = plan.carry_start + T;
  const double slower_place = std::clamp(1.0 + 0.1 * cx.balanced_cue(Cue::kBalanceLift), 0.9, 1.3);
  const double place_time = 0.55 * cx.transport * cx.rng.log_normal_factor(0.06) * slower_place;
  cx.place_start = plan.carry_end - 0.80 * place_time;
  plan.place.add(cx.place_start, place_time, 1.0, bell(cx, -0.06, 0.0, true));
  plan.place_end = cx.place_start + place_time;
  cx.release =
      plan.place_end + 0.12 + std::max(0.0, 0.08 * cx.balanced_cue(Cue::kBalanceLift)) + cx.rng.uniform(0.0, 0.10);
  cx.carry_mid = plan.carry.time_at_fraction(0.5);
}

// Grasp points on the rim, hands joining during the carry, letting go and
// returning to rest.
void plan_hands(PlanContext& cx) {
  TrialPlan& plan = cx.plan;
  const double side_angle[2] = {1.0, -1.0};  // left hand on +y
  cx.last_retreat = cx.release;
  for (std::size_t h = 0; h < 2; ++h) {
    HandPlan& hp = plan.hands[h];
    hp.swing_m = cx.st.arm_swing_m * cx.rng.log_normal_factor(0.3);
    const bool first = cx.in_first[h], second = cx.in_second[h];
    if (!first && !second) continue;
    const double uni = 135.0 * kDeg, bi = 100.0 * kDeg;
    if (first) {
      hp.grasp_angle = side_angle[h] * (cx.grip.first.bimanual() ? bi : uni);
    } else if (cx.grip.first.bimanual() || !cx.grip.second.bimanual()) {
      hp.grasp_angle = side_angle[h] * uni;  // C, D: the near side of the rim
    } else {
      hp.grasp_angle = -plan.hands[1 - h].grasp_angle;  // E, F: the joining hand mirrors the first one
    }
    hp.grasp_angle += cx.rng.normal(0.0, 6.0 * kDeg);
    if (!first) {  // joins during the carry
      hp.used = true;
      hp.contact = plan.handoff;
      hp.approach_start = plan.handoff - 0.8 * cx.tempo * cx.rng.log_normal_factor(0.08);
      hp.approach = hand_movement(cx, hp.approach_start, hp.contact, 0.0);
    }
    if (second) {
      hp.release = cx.release + (cx.grip.second.bimanual() ? cx.rng.uniform(0.0, 0.05) : 0.0);
    } else if (cx.grip.joins_mid_carry()) {  // C, D: hold together for a moment, some people for long
      hp.release = plan.handoff + cx.rng.uniform(0.18, 0.32 + cx.st.joint_hold_s) * cx.tempo;
    } else {  // H, I
      hp.release = plan.handoff + cx.rng.uniform(0.0, 0.05);
    }
    hp.retreat_end = hp.release + 1.1 * cx.tempo * cx.rng.log_normal_factor(0.08);
    hp.retreat = hand_movement(cx, hp.release, hp.retreat_end, 0.0);
    hp.arc_m = cx.st.hand_arc_m * cx.rng.log_normal_factor(0.2);
    if (second) cx.last_retreat = std::max(cx.last_retreat, hp.retreat_end);
  }
  cx.return_time = cx.last_retreat - cx.release;
}

// A hand that holds the bowl only for a moment mid-carry: its approach,
// hold and retreat. Steadying touches and the helping hand of a partly
// bimanual carry are drawn alike: from the markers the two look the same
// (the difference, a touch or a grip, shows in the fingers), so neither
// the annotator's label nor a classifier can rest on the timing.
void plan_mid_carry_hold(PlanContext& cx, std::size_t hand, bool steadying) {
  TrialPlan& plan = cx.plan;
  const double window_start = plan.carry_start + 0.05 * cx.carry_time, window_end = plan.carry_end - 0.3;
  const double hold = cx.rng.uniform(0.3, 1.3) * cx.tempo;
  const double approach = 0.7 * cx.tempo * cx.rng.log_normal_factor(0.1);
  if (window_end - window_start < hold + approach) return;
  HandPlan& hp = plan.hands[hand];
  hp.used = true;
  hp.steadying = steadying;
  hp.approach_start = cx.rng.uniform(window_start - approach, window_end - hold - approach);
  hp.contact = hp.approach_start + approach;
  hp.release = hp.contact + hold;
  hp.retreat_end = hp.release + 0.9 * cx.tempo * cx.rng.log_normal_factor(0.1);
  hp.approach = hand_movement(cx, hp.approach_start, hp.contact, 0.0);
  hp.retreat = hand_movement(cx, hp.release, hp.retreat_end, 0.0);
  hp.grasp_angle = (hand == 0 ? 1.0 : -1.0) * cx.rng.uniform(80.0, 130.0) * kDeg;
  hp.arc_m = cx.st.hand_arc_m * cx.rng.log_normal_factor(0.2);
  cx.last_retreat = cx.release;
  for (const HandPlan& h : plan.hands)
    if (h.used) cx.last_retreat = std::max(cx.last_retreat, h.retreat_end);
  cx.return_time = cx.last_retreat - cx.release;
}

// A one-handed carry (A, B): now and then the free hand comes over and
// steadies the bowl for a moment, more often when it is balanced.
void plan_steadying_touch(PlanContext& cx) {
  if (cx.grip.changes() || cx.grip.first.bimanual()) return;
  const double rate = cx.st.steadying_rate * std::exp(0.6 * cx.balanced_cue(Cue::kBalanceSteadying) - 0.3);
  if (!cx.rng.bernoulli(std::min(0.9, rate))) return;
  plan_mid_carry_hold(cx, cx.grip.first.right ? 0 : 1, true);
}

// A bimanual carry (G) in which the non-dominant hand only helps: it takes
// hold after the lift and lets go before the placing.
void plan_partial_bimanual(PlanContext& cx) {
  if (cx.grip.changes() || !cx.grip.first.bimanual()) return;
  if (!cx.rng.bernoulli(cx.st.partial_bimanual_rate)) return;
  const std::size_t helper = cx.participant.dominant_hand == Hand::kRight ? 0 : 1;
  cx.partial_bimanual = true;
  // The dominant hand carries alone most of the time and grips as in a one-handed carry.
  cx.plan.hands[1 - helper].grasp_angle = (helper == 0 ? -1.0 : 1.0) * (135.0 + cx.rng.normal(0.0, 6.0)) * kDeg;
  cx.plan.hands[helper] = HandPlan{};
  cx.plan.hands[helper].swing_m = cx.st.arm_swing_m;
  plan_mid_carry_hold(cx, helper, false);
}

// Grip state (trunk yaw towards, and lean away from, a one-handed load), and
// the trunk, pelvis and gaze turning.
void plan_trunk(PlanContext& cx) {
  TrialPlan& plan = cx.plan;
  const Scene& sc = plan.scene;
  const BetaBell minimum_jerk;
  auto grip_value = [&cx](const Grip& g) {
    if (cx.partial_bimanual) return cx.participant.dominant_hand == Hand::kRight ? 1.0 : -1.0;
    return g.bimanual() ? 0.0 : (g.right ? 1.0 : -1.0);
  };
  const double g1 = grip_value(cx.grip.first), g2 = grip_value(cx.grip.second);
  if (g1 != 0.0) plan.grip_state.add(plan.reach_start, cx.first_contact - plan.reach_start, g1, minimum_jerk);
  if (g2 != g1) {
    const double overlap = cx.grip.joins_mid_carry() && cx.grip.releases_mid_carry() ? 0.25 * cx.tempo : 0.0;
    plan.grip_state.add(plan.handoff - 0.25, 0.5 + overlap, g2 - g1, minimum_jerk);
  }
  if (g2 != 0.0) plan.grip_state.add(cx.release, cx.return_time, -g2, minimum_jerk);
  const double posture = cx.cue(Cue::kStrategyPosture);
  plan.grip_yaw =
      posture * 0.7 * std::atan(std::max(0.0, 0.5 * cx.body.shoulder_width - 0.7 * plan.bowl_radius) / sc.rho_start);
  plan.grip_lean = 0.75 * kDeg * (posture + cx.cue(Cue::kWeightPosture) * std::max(0.0, cx.felt_kg));

  plan.trunk_turn.add(plan.reach_start, 0.95 * cx.reach_time, 1.0, bell(cx, 0.0, 0.0, false));
  plan.pelvis_share = cx.st.pelvis_turn_share;
  plan.pelvis_turn.add(plan.reach_start + 0.05, 1.05 * cx.reach_time, 1.0, minimum_jerk);
  // The pelvis follows the trunk about 0.1 s later (en-bloc turning, the head leading).
  plan.pelvis_carry = plan.carry.shifted(0.1);
  plan.head_turn.add(plan.reach_start, 0.7 * cx.reach_time, 1.0, bell(cx, 0.0, 0.0, false));
  plan.head_carry = plan.carry.shifted(-cx.st.head_lead_s);
}

// Feet: pivot steps. The reach turn needs two steps when the pelvis turns by
// more than 10 deg; the carry turn alternating steps of at most
// step_turn_deg each and, when walking, of at most kWalkStride of the pivot's
// travel, each landing beside where the pivot then is, the last two bringing
// both feet to the final heading at the end pivot.
void plan_feet(PlanContext& cx, const BodyKinematics& kin) {
  TrialPlan& plan = cx.plan;
  const Scene& sc = plan.scene;
  RandomStream& rng = cx.rng;
  for (std::size_t f = 0; f < 2; ++f) {
    plan.foot_start[f] = foot_nominal(sc.pivot, cx.body, static_cast<int>(f), sc.heading0) +
                         Eigen::Vector2d(rng.normal(0.0, 0.008), rng.normal(0.0, 0.008));
    plan.foot_yaw_start[f] = foot_yaw(static_cast<int>(f), sc.heading0) + rng.normal(0.0, 3.0 * kDeg);
  }
  std::array<Eigen::Vector2d, 2> foot_now = plan.foot_start;
  std::array<double, 2> yaw_now = plan.foot_yaw_start;
  const double step_time = cx.st.step_duration_s * std::sqrt(cx.tempo) * rng.log_normal_factor(0.05);
  double last_step_end = 0.0;
  auto add_step = [&](int f, double start, double pelvis_heading, const Eigen::Vector2d& pivot) {
    const auto fi = static_cast<std::size_t>(f);
    FootStep s;
    s.foot = f;
    s.start = start;
    s.end = start + step_time;
    s.from = foot_now[fi];
    s.yaw_from = yaw_now[fi];
    s.to = foot_nominal(pivot, cx.body, f, pelvis_heading) +
           Eigen::Vector2d(rng.normal(0.0, 0.006), rng.normal(0.0, 0.006));
    s.yaw_to = foot_yaw(f, pelvis_heading) + rng.normal(0.0, 2.0 * kDeg);
    s.height = rng.uniform(0.025, 0.05);
    foot_now[fi] = s.to;
    yaw_now[fi] = s.yaw_to;
    last_step_end = s.end;
    plan.steps.push_back(s);
  };
  const double pelvis_at_grasp = sc.heading0 + plan.pelvis_share * (sc.alpha_start - sc.heading0);
  const double reach_pelvis_turn = pelvis_at_grasp - sc.heading0;
  if (std::abs(reach_pelvis_turn) > 10.0 * kDeg) {
    const bool turning_left = reach_pelvis_turn > 0;
    const int lead = (turning_left == cx.st.lead_with_turn_side_foot) ? 0 : 1;
    add_step(lead, plan.reach_start + 0.08, pelvis_at_grasp, sc.pivot);
    add_step(1 - lead, last_step_end + rng.uniform(0.04, 0.08), pelvis_at_grasp, sc.pivot);
  }
  const double final_heading = sc.alpha_start + sc.turn;
  const double carry_pelvis_turn = final_heading - pelvis_at_grasp;
  const int n_steps = std::max(
      {2, static_cast<int>(std::ceil(std::abs(carry_pelvis_turn) / (cx.st.step_turn_deg * kDeg))), walk_steps(sc) + 1});
  const double pc0 = plan.pelvis_carry.start(), pc1 = plan.pelvis_carry.end();
  const double first_step = std::max(pc0 - 0.05, last_step_end + 0.05);
  const double spacing = std::max(step_time + 0.06, (pc1 + 0.1 - first_step) / n_steps);
  int foot = ((carry_pelvis_turn > 0) == cx.st.lead_with_turn_side_foot) ? 0 : 1;
  for (int i = 0; i < n_steps; ++i) {
    const double start = first_step + i * spacing;
    const double landing = std::min(start + step_time + 0.2, pc1);
    const bool last = i >= n_steps - 2;
    add_step(foot, start, last ? final_heading : kin.pelvis_yaw(landing), last ? sc.pivot_end : kin.pivot(landing));
    foot = 1 - foot;
  }
}

// Where a hand on its way to, on, or back from the bowl would be out of
// reach (joining the moving bowl, the end of a transition), bend a little
// more for that moment: a smooth raise, hold and release of the flexion.
void add_reach_flexion(PlanContext& cx, const BodyKinematics& kin, double margin) {
  TrialPlan& plan = cx.plan;
  const BetaBell minimum_jerk;
  std::vector<std::pair<double, double>> need;  // (time, extra flexion)
  for (double tk = plan.reach_start; tk <= cx.last_retreat; tk += 0.08) {
    double extra = 0;
    for (std::size_t h = 0; h < 2; ++h) {
      const HandPlan& hp = plan.hands[h];
      if (!hp.used || tk < hp.approach_start || tk > hp.retreat_end) continue;
      const Hand hand = h == 0 ? Hand::kLeft : Hand::kRight;
      const Eigen::Vector3d at = kin.hand(hand, tk);
      if (kin.within_reach(hand, tk, at, kin.flexion(tk), 0.99)) continue;
      extra = std::max(extra, kin.required_flexion(hand, tk, at, 0.97) - kin.flexion(tk));
    }
    need.emplace_back(tk, extra);
  }
  for (std::size_t i = 0; i < need.size();) {
    if (need[i].second <= 0) {
      ++i;
      continue;
    }
    std::size_t j = i;
    double peak = 0;
    while (j < need.size() && need[j].second > 0) peak = std::max(peak, need[j++].second);
    const double a = need[i].first - 0.08, b = need[j - 1].first + 0.08;
    plan.flexion.add(a - 0.35, 0.35, peak + margin, minimum_jerk);
    plan.flexion.add(b, 0.35, -(peak + margin), minimum_jerk);
    i = j;
  }
}

// Trunk flexion: personal style plus the load, and at least what the reach
// needs (the hand within 96 % of the arm's reach) at contact, during the
// carry and at placing.
void plan_flexion(PlanContext& cx, const BodyKinematics& kin) {
  TrialPlan& plan = cx.plan;
  RandomStream& rng = cx.rng;
  const BetaBell minimum_jerk;
  const double load = cx.cue(Cue::kWeightPosture) * cx.felt_kg;
  plan.flexion0 = (3.0 + rng.normal(0.0, 1.0)) * kDeg;
  double f_grasp = plan.flexion0 + std::max(0.0, cx.st.reach_flexion_deg + 2.0 * load + rng.normal(0.0, 2.0)) * kDeg;
  double f_carry = std::max(0.0, cx.st.carry_flexion_deg + 1.5 * load + rng.normal(0.0, 1.5)) * kDeg;
  double f_place = plan.flexion0 + std::max(0.0, cx.st.reach_flexion_deg + 2.0 * load + rng.normal(0.0, 2.0)) * kDeg;
  const double margin = 1.0 * kDeg;
  for (std::size_t h = 0; h < 2; ++h) {
    const Hand hand = h == 0 ? Hand::kLeft : Hand::kRight;
    const HandPlan& hp = plan.hands[h];
    if (!hp.used) continue;
    if (cx.in_first[h])
      f_grasp = std::max(f_grasp, kin.required_flexion(hand, hp.contact, kin.grasp_point(hand, hp.contact)) + margin);
    if (cx.in_second[h])
      f_place =
          std::max(f_place, kin.required_flexion(hand, plan.place_end, kin.grasp_point(hand, plan.place_end)) + margin);
    // Mid-carry the bowl is lifted and near the body: less flexion is needed.
    for (int k = -1; k <= 1; ++k) {
      const double tk = cx.carry_mid + 0.15 * k * cx.carry_time;
      if (tk >= hp.contact && tk <= hp.release)
        f_carry = std::max(f_carry, kin.required_flexion(hand, tk, kin.grasp_point(hand, tk)) + margin);
    }
  }
  // The trunk flexes early in the reach, so the hand stays within reach on its way.
  plan.flexion.add(plan.reach_start, 0.8 * (cx.first_contact - plan.reach_start), f_grasp - plan.flexion0,
                   BetaBell::from_shape(0.4, 4.0));
  plan.flexion.add(plan.lift_start, cx.carry_mid - plan.lift_start, f_carry - f_grasp, minimum_jerk);
  plan.flexion.add(cx.carry_mid, plan.place_end - cx.carry_mid, f_place - f_carry, minimum_jerk);
  plan.flexion.add(cx.release, 1.1 * cx.return_time, plan.flexion0 - f_place, minimum_jerk);
  add_reach_flexion(cx, kin, margin);
}

// Head pitch: down at the bowl to reach; during the carry a sequence of
// fixations, each on the bowl (down) or on the target table (up), the bowl
// watched more often when balanced; down again to place; up when done.
void plan_head(PlanContext& cx) {
  TrialPlan& plan = cx.plan;
  RandomStream& rng = cx.rng;
  const BetaBell minimum_jerk;
  plan.head_pitch0 = rng.normal(2.0, 2.0) * kDeg;
  const double down = cx.st.head_pitch_down_deg * kDeg;
  const double up = rng.uniform(0.45, 0.75) * down;  // how far up a look at the target goes
  const double watch_logit = cx.st.bowl_watch - 1.0 + 2.5 * cx.balanced_cue(Cue::kBalanceGaze);
  const double p_watch = 1.0 / (1.0 + std::exp(-watch_logit));
  plan.head_pitch.add(plan.reach_start, 0.6 * cx.reach_time, down, minimum_jerk);
  double level = 0.0;  // 0: on the bowl, 1: on the target
  double t = plan.carry_start;
  const double end = cx.place_start - 0.35;
  while (t < end - 0.2) {
    const double fixation = std::min(rng.uniform(0.25, 0.9), end - t);
    const double target = rng.bernoulli(p_watch) ? 0.0 : 1.0;
    const double shift = std::min(0.25, 0.8 * fixation);
    if (target != level) plan.head_pitch.add(t, shift, -(target - level) * up, minimum_jerk);
    level = target;
    t += fixation;
  }
  if (level != 0.0) plan.head_pitch.add(std::max(t, end), 0.4, level * up, minimum_jerk);
  plan.head_pitch.add(cx.release, 0.6 * cx.return_time, -down, minimum_jerk);
}

// Bowl tilt: a one-handed carry lets the far side dip; the balanced bowl is
// kept more level.
void plan_tilt(PlanContext& cx) {
  TrialPlan& plan = cx.plan;
  const bool one_handed = !cx.grip.first.bimanual() || !cx.grip.second.bimanual() || cx.partial_bimanual;
  const double free_tilt = one_handed ? 3.0 : 1.5;
  const double kept_level = std::clamp(0.85 * cx.balanced_cue(Cue::kBalanceTilt), -0.5, 0.95);
  plan.tilt = free_tilt * (1.0 - kept_level) * kDeg * cx.rng.log_normal_factor(0.45);
  if (one_handed) {
    const Hand dominant = cx.participant.dominant_hand;
    const int holder = cx.partial_bimanual         ? (dominant == Hand::kRight ? 1 : 0)
                       : !cx.grip.first.bimanual() ? (cx.grip.first.right ? 1 : 0)
                                                   : (cx.grip.second.right ? 1 : 0);
    plan.tilt_axis_angle = plan.hands[static_cast<std::size_t>(holder)].grasp_angle + 0.5 * std::numbers::pi;
    plan.tilt = -plan.tilt;  // the side away from the hand goes down
  } else {
    plan.tilt_axis_angle = cx.rng.uniform(0.0, 2.0 * std::numbers::pi);
  }
}

// Postural sway in quiet standing; shoulder soft tissue.
void plan_sway(PlanContext& cx) {
  TrialPlan& plan = cx.plan;
  RandomStream& rng = cx.rng;
  plan.sway_m = cx.st.sway_m;
  plan.sway_phase = {rng.uniform(0.1, 0.3), rng.uniform(0.0, 2.0 * std::numbers::pi), rng.uniform(0.1, 0.3),
                     rng.uniform(0.0, 2.0 * std::numbers::pi)};
  plan.soft_tissue_m = cx.st.soft_tissue_m * rng.log_normal_factor(0.15);
}

// End of the motion, then standing still again: the frame count.
void plan_duration(PlanContext& cx) {
  TrialPlan& plan = cx.plan;
  double end = std::max({cx.last_retreat, plan.pelvis_carry.end(), plan.flexion.end(), plan.head_pitch.end(),
                         plan.grip_state.end(), plan.place_end});
  for (const FootStep& s : plan.steps) end = std::max(end, s.end);
  for (const HandPlan& hp : plan.hands)
    if (hp.used) end = std::max(end, hp.retreat_end);
  plan.motion_end = end;
  const double duration = end + cx.rng.uniform(0.55, 1.0);
  plan.frames = static_cast<int64_t>(std::floor(duration * cx.options.rate_hz)) + 1;
}

}  // namespace

TrialPlan plan_trial(const Participant& participant, const TrialCondition& condition, RandomStream& rng,
                     const PlanOptions& options) {
  TrialPlan plan;
  plan.rate_hz = options.rate_hz;
  PlanContext cx(participant, condition, options, rng, plan);
  plan_tempo(cx);
  plan_scene(cx);
  plan_bowl(cx);
  plan_reach(cx);
  plan_transport(cx);
  plan_hands(cx);
  plan_steadying_touch(cx);
  plan_partial_bimanual(cx);
  plan_trunk(cx);
  const BodyKinematics kin(participant, plan);
  plan_feet(cx, kin);
  plan_flexion(cx, kin);
  plan_head(cx);
  plan_tilt(cx);
  plan_sway(cx);
  plan_duration(cx);
  plan_recording_faults(plan, condition.c7_missing, options, rng);
  plan.annotated_strategy = annotate_strategy(plan, condition.strategy, options, rng);
  return plan;
}

}  // namespace motion::sim
