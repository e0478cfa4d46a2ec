#include "core/sim/trial_plan.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/sim/body_kinematics.h"

// Label effects, each sized so that the object's weight stays the hardest
// condition to read from the motion (its effect is smaller than the spread of
// the participants' tempo, participant.h) and the strategy the easiest (it
// decides which hands move):
//  - Weight. Heavier objects are transported more slowly and the phase
//    between contact and lift-off, in which grip and load forces build up,
//    lasts longer (Johansson & Westling 1988, Exp Brain Res 71:59-71; Gordon,
//    Westling, Cole & Johansson 1993, J Neurophysiol 69(6):1789-1796). Reach
//    kinematics change little, the movements after contact are slower for
//    heavier objects (Weir, MacKenzie, Marteniuk, Cargoe & Frazer 1991, J Mot
//    Behav 23(3):192-204; Eastough & Edwards 2007, Exp Brain Res
//    176(1):193-198). Here: +7 % transport duration per kg, lift +10 % more per
//    kg, loading phase +0.10 s per kg. Heavier loads are also lifted with a
//    little more trunk flexion (+2 deg per kg) and held closer to the body
//    (+2 cm per kg): modelling assumptions, not taken from a study.
//  - Balance. Carrying an object with internal dynamics (a cup of coffee, a
//    ball in a cup) makes people move more slowly and more smoothly, keeping
//    the object level (Nagengast, Braun & Wolpert 2009, PLoS Comput Biol
//    5(6):e1000419; Hasson, Shen & Sternad 2012, J Neurophysiol
//    108(5):1349-1365). Here: lift, carry and place 20 % slower, their speed
//    profiles more symmetric and less peaked, the bowl's tilt 0.35 deg instead
//    of 1.5-3 deg, a lower lift, a longer placing and release, and the head
//    keeps looking down at the bowl during the carry instead of up towards
//    the target table.
//  - Size. Reaching obeys Fitts' law (Fitts 1954, J Exp Psychol 47(6):381-391):
//    movement time a + b log2(2D/W), the rim region that affords a grip, W,
//    growing with the bowl; smaller targets also peak earlier (a longer
//    deceleration phase, Marteniuk, MacKenzie, Jeannerod, Athenes & Dugas
//    1987, Can J Psychol 41(3):365-378), as does placing.
//  - Strategy: which hands move, when; a change of grip splits the carry into
//    two overlapping sub-movements with the hand-off in the slow-down.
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

Eigen::Vector2d foot_nominal(const Scene& sc, const Anthropometry& b, int foot, double pelvis_yaw) {
  const double side = foot == 0 ? 0.5 : -0.5;
  return sc.pivot + side * b.stance_width * Eigen::Vector2d(-std::sin(pelvis_yaw), std::cos(pelvis_yaw));
}

constexpr double kToeOut = 6.0 * kDeg;
double foot_yaw(int foot, double pelvis_yaw) { return pelvis_yaw + (foot == 0 ? kToeOut : -kToeOut); }

}  // namespace

TrialPlan plan_trial(const Participant& participant, const TrialCondition& condition, RandomStream& rng,
                     const PlanOptions& options) {
  TrialPlan plan;
  plan.rate_hz = options.rate_hz;
  const MotorStyle& st = participant.style;
  const Anthropometry& body = participant.body;
  const double stature = body.stature;
  const double kg = condition.weight_kg();
  const bool balanced = condition.balanced;
  const double diameter = condition.bowl_diameter_m();
  plan.bowl_radius = 0.5 * diameter;
  plan.bowl_height = condition.bowl_height_m();
  const GripPlan grip = grip_plan(condition.strategy);

  // Durations: the person's tempo with a trial-to-trial spread of 6 %, and
  // the object's effects on everything done while holding it.
  const double tempo = st.tempo * rng.log_normal_factor(0.06);
  const double weight_factor = 1.0 + 0.07 * (kg - 0.64);
  const double balance_factor = balanced ? 1.20 : 1.0;
  const double transport = tempo * weight_factor * balance_factor;

  // Speed profile of one movement: the person's mean time to peak and
  // sharpness with a trial-to-trial spread; movements of the balanced bowl
  // are more symmetric and less peaked.
  auto bell = [&](double ttp_shift, double sharpness_shift, bool moves_bowl) {
    double ttp = st.time_to_peak + ttp_shift + rng.normal(0.0, 0.07);
    double k = st.sharpness + sharpness_shift + rng.normal(0.0, 0.6);
    if (moves_bowl && balanced) {
      ttp += 0.4 * (0.5 - ttp);
      k -= 0.4;
    }
    return BetaBell::from_shape(std::clamp(ttp, 0.22, 0.65), std::clamp(k, 3.0, 7.5));
  };
  const BetaBell minimum_jerk;

  // A free hand movement over [start, end]: a primary sub-movement and, in
  // 75 % of them, a small corrective one (5-25 % of the distance) starting in
  // the primary's deceleration phase, as in the stochastic optimised
  // sub-movement model of aimed movements (Meyer, Abrams, Kornblum, Wright &
  // Smith 1988, Psychol Rev 95(3):340-370). It lengthens the low-speed tail:
  // earlier relative peaks and higher peak / mean speed, as in real reaches.
  auto hand_movement = [&](double start, double end, double ttp_shift) {
    MovementProfile m;
    const double total = end - start;
    if (rng.bernoulli(0.75)) {
      const double c = rng.uniform(0.05, 0.25);
      const double a = rng.uniform(0.60, 0.90), b = rng.uniform(0.35, 0.60);
      const double primary = total / std::max(1.0, a + b);
      m.add(start, primary, 1.0 - c, bell(ttp_shift, 0.0, false));
      m.add(start + a * primary, end - (start + a * primary), c, bell(0.0, 0.0, false));
    } else {
      m.add(start, total, 1.0, bell(ttp_shift, 0.0, false));
    }
    return m;
  };

  // Scene.
  Scene& sc = plan.scene;
  sc.table_height = 0.75;
  sc.bowl_start = Eigen::Vector2d(-0.5 + rng.normal(0.0, 0.01), rng.normal(0.0, 0.01));
  sc.bowl_end = Eigen::Vector2d(0.5 + rng.normal(0.0, 0.01), rng.normal(0.0, 0.01));
  const double rho =
      std::clamp(st.stand_distance * stature + 0.25 * plan.bowl_radius + rng.normal(0.0, 0.015), 0.56, 0.80);
  sc.pivot = Eigen::Vector2d(rng.normal(0.0, 0.02), -std::sqrt(rho * rho - 0.25));
  const Eigen::Vector2d to_start = sc.bowl_start - sc.pivot, to_end = sc.bowl_end - sc.pivot;
  sc.alpha_start = std::atan2(to_start.y(), to_start.x());
  sc.alpha_end = std::atan2(to_end.y(), to_end.x());
  sc.rho_start = to_start.norm();
  sc.rho_end = to_end.norm();
  sc.turn = wrap_angle(sc.alpha_end - sc.alpha_start);
  const double orientation_offset[3] = {0.0, 45.0 * kDeg, -45.0 * kDeg};
  const double offset = orientation_offset[static_cast<int>(condition.orientation)] + rng.normal(0.0, 4.0 * kDeg);
  sc.heading0 = sc.alpha_start + offset;

  // The bowl.
  plan.bowl_yaw0 = sc.alpha_start;
  plan.marker_angle = rng.uniform(-70.0, 70.0) * kDeg;
  plan.lift_height = st.lift_height_m * (balanced ? 0.8 : 1.0) * rng.log_normal_factor(0.15);
  // Carried nearer the body than it stands on the table (elbows flexed).
  const double carry_radius = st.carry_radius * stature + 0.5 * plan.bowl_radius - 0.02 * (kg - 1.14);
  plan.closeness = std::clamp(0.5 * (sc.rho_start + sc.rho_end) - carry_radius + rng.normal(0.0, 0.01), 0.0, 0.35);

  // Timeline.
  double t = rng.uniform(0.55, 1.0);  // standing still
  plan.reach_start = t;
  const double fitts_id = std::log2(2.0 * 0.45 / (0.03 + 0.25 * diameter));
  const double reach_time =
      tempo * (0.60 + 0.15 * fitts_id) * (grip.first.bimanual() ? 1.05 : 1.0) + 0.004 * std::abs(offset) / kDeg;
  const double reach_ttp_shift = -0.04 * (0.24 - diameter) / 0.12;  // small targets: longer deceleration

  std::array<HandPlan, 2>& hands = plan.hands;
  const std::array<bool, 2> in_first = {grip.first.left, grip.first.right};
  const std::array<bool, 2> in_second = {grip.second.left, grip.second.right};
  double last_contact = t, first_contact = 1e9;
  for (int h = 0; h < 2; ++h) {
    if (!in_first[static_cast<std::size_t>(h)]) continue;
    HandPlan& hp = hands[static_cast<std::size_t>(h)];
    hp.used = true;
    hp.approach_start = t + (grip.first.bimanual() ? rng.uniform(0.0, 0.06) : 0.0);
    hp.contact = hp.approach_start + reach_time * rng.log_normal_factor(0.04);
    hp.approach = hand_movement(hp.approach_start, hp.contact, reach_ttp_shift);
    last_contact = std::max(last_contact, hp.contact);
    first_contact = std::min(first_contact, hp.contact);
  }
  plan.load_s =
      (0.12 + 0.10 * kg) * std::sqrt(tempo) * rng.log_normal_factor(0.15) + (grip.first.bimanual() ? 0.04 : 0.0);
  plan.lift_start = last_contact + plan.load_s;
  const double lift_time = 0.50 * transport * (1.0 + 0.10 * (kg - 0.64)) * rng.log_normal_factor(0.06);
  plan.lift.add(plan.lift_start, lift_time, 1.0, bell(0.05, 0.0, true));
  plan.carry_start = plan.lift_start + 0.30 * lift_time;
  const double carry_time =
      transport * (1.0 + 0.6 * std::abs(sc.turn)) * rng.log_normal_factor(0.05) + (grip.changes() ? 0.25 * tempo : 0.0);
  if (!grip.changes()) {
    plan.carry.add(plan.carry_start, carry_time, 1.0, bell(0.0, 0.0, true));
  } else {
    const double fraction = rng.uniform(0.40, 0.55);
    const double second_start = plan.carry_start + 0.40 * carry_time;
    plan.carry.add(plan.carry_start, 0.55 * carry_time, fraction, bell(0.0, 0.3, true));
    plan.carry.add(second_start, 0.60 * carry_time, 1.0 - fraction, bell(0.0, 0.3, true));
    plan.handoff = second_start + 0.075 * carry_time;
  }
  plan.carry_end = plan.carry_start + carry_time;
  const double place_time = 0.55 * transport * rng.log_normal_factor(0.06) * (balanced ? 1.1 : 1.0);
  const double place_start = plan.carry_end - 0.80 * place_time;
  plan.place.add(place_start, place_time, 1.0, bell(-0.06, 0.0, true));
  plan.place_end = place_start + place_time;
  const double release = plan.place_end + 0.12 + (balanced ? 0.08 : 0.0) + rng.uniform(0.0, 0.10);

  // Hands: grasp points, joining and letting go.
  const double side_angle[2] = {1.0, -1.0};  // left hand on +y
  double last_retreat = release;
  for (int h = 0; h < 2; ++h) {
    const auto hi = static_cast<std::size_t>(h);
    HandPlan& hp = hands[hi];
    const bool first = in_first[hi], second = in_second[hi];
    if (!first && !second) continue;
    const double uni = 135.0 * kDeg, bi = 100.0 * kDeg;
    if (first) {
      hp.grasp_angle = side_angle[h] * (grip.first.bimanual() ? bi : uni);
    } else if (grip.first.bimanual() || !grip.second.bimanual()) {
      hp.grasp_angle = side_angle[h] * uni;  // C, D: the near side of the rim
    } else {
      // E, F: the joining hand mirrors the first one.
      hp.grasp_angle = -hands[1 - hi].grasp_angle;
    }
    hp.grasp_angle += rng.normal(0.0, 6.0 * kDeg);
    if (!first) {  // joins during the carry
      hp.used = true;
      hp.contact = plan.handoff;
      hp.approach_start = plan.handoff - 0.8 * tempo * rng.log_normal_factor(0.08);
      hp.approach = hand_movement(hp.approach_start, hp.contact, 0.0);
    }
    if (second) {
      hp.release = release + (grip.second.bimanual() ? rng.uniform(0.0, 0.05) : 0.0);
    } else if (grip.joins_mid_carry()) {  // C, D: hold together for a moment
      hp.release = plan.handoff + rng.uniform(0.18, 0.32) * tempo;
    } else {  // H, I
      hp.release = plan.handoff + rng.uniform(0.0, 0.05);
    }
    hp.retreat_end = hp.release + 1.1 * tempo * rng.log_normal_factor(0.08);
    hp.retreat = hand_movement(hp.release, hp.retreat_end, 0.0);
    hp.arc_m = st.hand_arc_m * rng.log_normal_factor(0.2);
    if (second) last_retreat = std::max(last_retreat, hp.retreat_end);
  }
  const double return_time = last_retreat - release;

  // Grip state: trunk yaw towards, and lean away from, a one-handed load.
  auto grip_value = [](const Grip& g) { return g.bimanual() ? 0.0 : (g.right ? 1.0 : -1.0); };
  const double g1 = grip_value(grip.first), g2 = grip_value(grip.second);
  if (g1 != 0.0) plan.grip_state.add(plan.reach_start, first_contact - plan.reach_start, g1, minimum_jerk);
  if (g2 != g1) {
    const double overlap = grip.joins_mid_carry() && grip.releases_mid_carry() ? 0.25 * tempo : 0.0;
    plan.grip_state.add(plan.handoff - 0.25, 0.5 + overlap, g2 - g1, minimum_jerk);
  }
  if (g2 != 0.0) plan.grip_state.add(release, return_time, -g2, minimum_jerk);
  plan.grip_yaw = 0.7 * std::atan(std::max(0.0, 0.5 * body.shoulder_width - 0.7 * plan.bowl_radius) / sc.rho_start);
  plan.grip_lean = 1.5 * kDeg * kg;

  // Trunk, pelvis and gaze turning.
  plan.trunk_turn.add(plan.reach_start, 0.95 * reach_time, 1.0, bell(0.0, 0.0, false));
  plan.pelvis_share = st.pelvis_turn_share;
  plan.pelvis_turn.add(plan.reach_start + 0.05, 1.05 * reach_time, 1.0, minimum_jerk);
  // The pelvis follows the trunk about 0.1 s later (en-bloc turning, the head leading).
  plan.pelvis_carry = plan.carry.shifted(0.1);
  plan.head_turn.add(plan.reach_start, 0.7 * reach_time, 1.0, bell(0.0, 0.0, false));
  plan.head_carry = plan.carry.shifted(-st.head_lead_s);

  const BodyKinematics kin(participant, plan);

  // Feet: pivot steps. The reach turn needs two steps when the pelvis turns
  // by more than 10 deg; the carry turn alternating steps of at most
  // step_turn_deg each, the last two bringing both feet to the final heading.
  for (int f = 0; f < 2; ++f) {
    const auto fi = static_cast<std::size_t>(f);
    plan.foot_start[fi] =
        foot_nominal(sc, body, f, sc.heading0) + Eigen::Vector2d(rng.normal(0.0, 0.008), rng.normal(0.0, 0.008));
    plan.foot_yaw_start[fi] = foot_yaw(f, sc.heading0) + rng.normal(0.0, 3.0 * kDeg);
  }
  std::array<Eigen::Vector2d, 2> foot_now = plan.foot_start;
  std::array<double, 2> yaw_now = plan.foot_yaw_start;
  const double step_time = st.step_duration_s * std::sqrt(tempo) * rng.log_normal_factor(0.05);
  double last_step_end = 0.0;
  auto add_step = [&](int f, double start, double pelvis_heading) {
    const auto fi = static_cast<std::size_t>(f);
    FootStep s;
    s.foot = f;
    s.start = start;
    s.end = start + step_time;
    s.from = foot_now[fi];
    s.yaw_from = yaw_now[fi];
    s.to = foot_nominal(sc, body, f, pelvis_heading) + Eigen::Vector2d(rng.normal(0.0, 0.006), rng.normal(0.0, 0.006));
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
    const int lead = (turning_left == st.lead_with_turn_side_foot) ? 0 : 1;
    const double s1 = plan.reach_start + 0.08;
    add_step(lead, s1, pelvis_at_grasp);
    add_step(1 - lead, last_step_end + rng.uniform(0.04, 0.08), pelvis_at_grasp);
  }
  const double final_heading = sc.alpha_start + sc.turn;
  const double carry_pelvis_turn = final_heading - pelvis_at_grasp;
  const int n_steps = std::max(2, static_cast<int>(std::ceil(std::abs(carry_pelvis_turn) / (st.step_turn_deg * kDeg))));
  const double pc0 = plan.pelvis_carry.start(), pc1 = plan.pelvis_carry.end();
  const double first_step = std::max(pc0 - 0.05, last_step_end + 0.05);
  const double spacing = std::max(step_time + 0.06, (pc1 + 0.1 - first_step) / n_steps);
  const bool turning_left = carry_pelvis_turn > 0;
  int foot = (turning_left == st.lead_with_turn_side_foot) ? 0 : 1;
  for (int i = 0; i < n_steps; ++i) {
    const double start = first_step + i * spacing;
    const double heading = i >= n_steps - 2 ? final_heading : kin.pelvis_yaw(std::min(start + step_time + 0.2, pc1));
    add_step(foot, start, heading);
    foot = 1 - foot;
  }

  // Trunk flexion: personal style plus the load, and at least what the reach
  // needs (the hand within 96 % of the arm's reach) at contact, during the
  // carry and at placing.
  plan.flexion0 = (3.0 + rng.normal(0.0, 1.0)) * kDeg;
  double f_grasp = plan.flexion0 + (st.reach_flexion_deg + 2.0 * kg + rng.normal(0.0, 2.0)) * kDeg;
  double f_carry = (st.carry_flexion_deg + 1.5 * kg + rng.normal(0.0, 1.5)) * kDeg;
  double f_place = plan.flexion0 + (st.reach_flexion_deg + 2.0 * kg + rng.normal(0.0, 2.0)) * kDeg;
  const double margin = 1.0 * kDeg;
  const double carry_mid = plan.carry.time_at_fraction(0.5);
  for (int h = 0; h < 2; ++h) {
    const Hand hand = h == 0 ? Hand::kLeft : Hand::kRight;
    const HandPlan& hp = hands[static_cast<std::size_t>(h)];
    if (!hp.used) continue;
    if (in_first[static_cast<std::size_t>(h)])
      f_grasp = std::max(f_grasp, kin.required_flexion(hand, hp.contact, kin.grasp_point(hand, hp.contact)) + margin);
    if (in_second[static_cast<std::size_t>(h)])
      f_place =
          std::max(f_place, kin.required_flexion(hand, plan.place_end, kin.grasp_point(hand, plan.place_end)) + margin);
    // Mid-carry the bowl is lifted and near the body: less flexion is needed.
    for (int k = -1; k <= 1; ++k) {
      const double tk = carry_mid + 0.15 * k * carry_time;
      if (tk >= hp.contact && tk <= hp.release)
        f_carry = std::max(f_carry, kin.required_flexion(hand, tk, kin.grasp_point(hand, tk)) + margin);
    }
  }
  // The trunk flexes early in the reach, so the hand stays within reach on its way.
  plan.flexion.add(plan.reach_start, 0.8 * (first_contact - plan.reach_start), f_grasp - plan.flexion0,
                   BetaBell::from_shape(0.4, 4.0));
  plan.flexion.add(plan.lift_start, carry_mid - plan.lift_start, f_carry - f_grasp, minimum_jerk);
  plan.flexion.add(carry_mid, plan.place_end - carry_mid, f_place - f_carry, minimum_jerk);
  plan.flexion.add(release, 1.1 * return_time, plan.flexion0 - f_place, minimum_jerk);
  // Where a hand on its way to, on, or back from the bowl would be out of
  // reach (joining the moving bowl, the end of a transition), bend a little more for
  // that moment: a smooth raise, hold and release of the flexion.
  {
    std::vector<std::pair<double, double>> need;  // (time, extra flexion)
    const double t0 = plan.reach_start, t1 = last_retreat;
    for (double tk = t0; tk <= t1; tk += 0.08) {
      double extra = 0;
      for (int h = 0; h < 2; ++h) {
        const HandPlan& hp = hands[static_cast<std::size_t>(h)];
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

  // Head pitch: look down at the bowl to reach; during the carry look up
  // towards the second table, unless balancing (then keep watching the bowl);
  // down again to place; up when done.
  plan.head_pitch0 = rng.normal(2.0, 2.0) * kDeg;
  const double down = st.head_pitch_down_deg * kDeg;
  const double up = (balanced ? 0.15 : 0.6) * down;
  plan.head_pitch.add(plan.reach_start, 0.6 * reach_time, down, minimum_jerk);
  plan.head_pitch.add(plan.carry_start, 0.45 * carry_time, -up, minimum_jerk);
  plan.head_pitch.add(place_start - 0.35, 0.5, up, minimum_jerk);
  plan.head_pitch.add(release, 0.6 * return_time, -down, minimum_jerk);

  // Bowl tilt: a one-handed carry lets the far side dip; the balanced bowl is kept level.
  const bool one_handed = !grip.first.bimanual() || !grip.second.bimanual();
  const double tilt_deg = balanced ? 0.35 : (one_handed ? 3.0 : 1.5);
  plan.tilt = tilt_deg * kDeg * rng.log_normal_factor(0.35);
  if (one_handed) {
    const int holder = !grip.first.bimanual() ? (grip.first.right ? 1 : 0) : (grip.second.right ? 1 : 0);
    plan.tilt_axis_angle = hands[static_cast<std::size_t>(holder)].grasp_angle + 0.5 * std::numbers::pi;
    plan.tilt = -plan.tilt;  // the side away from the hand goes down
  } else {
    plan.tilt_axis_angle = rng.uniform(0.0, 2.0 * std::numbers::pi);
  }

  // Postural sway in quiet standing.
  plan.sway_m = st.sway_m;
  plan.sway_phase = {rng.uniform(0.1, 0.3), rng.uniform(0.0, 2.0 * std::numbers::pi), rng.uniform(0.1, 0.3),
                     rng.uniform(0.0, 2.0 * std::numbers::pi)};

  // End of the motion, then standing still again.
  double end = std::max({last_retreat, last_step_end, plan.pelvis_carry.end(), plan.flexion.end(),
                         plan.head_pitch.end(), plan.grip_state.end(), plan.place_end});
  for (const HandPlan& hp : hands)
    if (hp.used) end = std::max(end, hp.retreat_end);
  plan.motion_end = end;
  const double duration = end + rng.uniform(0.55, 1.0);
  plan.frames = static_cast<int64_t>(std::floor(duration * options.rate_hz)) + 1;

  // Recording: short gaps (< 0.1 s) in some trials, and the noise stream.
  // A gap lasts at most the number of frames strictly shorter than 0.1 s.
  const int64_t max_len = static_cast<int64_t>(std::ceil(0.1 * options.rate_hz - 1e-9)) - 1;
  if (rng.bernoulli(options.gap_trial_fraction) && max_len >= 1) {
    const int64_t min_len = std::min<int64_t>(2, max_len);
    const int n = 1 + static_cast<int>(rng.below(3));
    for (int i = 0; i < n; ++i) {
      MarkerGap g;
      do {
        g.marker = static_cast<int>(rng.below(kMarkerCount));
      } while (condition.c7_missing && g.marker == 4);
      g.frames = min_len + static_cast<int64_t>(rng.below(static_cast<uint64_t>(max_len - min_len + 1)));
      g.first_frame =
          static_cast<int64_t>(rng.below(static_cast<uint64_t>(std::max<int64_t>(1, plan.frames - g.frames))));
      plan.gaps.push_back(g);
    }
  }
  plan.noise_seed = rng.next();
  return plan;
}

}  // namespace motion::sim
