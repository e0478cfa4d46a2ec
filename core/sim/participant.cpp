#include "core/sim/participant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "core/random/random.h"

namespace motion::sim {
namespace {

constexpr uint64_t kParticipantStream = 0x5041525449ull;  // "PARTI"
constexpr uint64_t kHandednessStream = 0x48414e44ull;     // "HAND"

}  // namespace

Anthropometry mean_anthropometry(double stature) {
  const double h = stature;
  Anthropometry a;
  a.stature = h;
  a.shoulder_height = 0.818 * h;
  a.hip_height = 0.530 * h;
  a.lumbar_height = 0.600 * h;
  a.c7_height = 0.845 * h;
  a.neck_height = 0.870 * h;
  a.shoulder_width = 0.230 * h;
  a.c7_depth = 0.035 * h;
  a.arm_reach = (0.186 + 0.146 + 0.040) * h;
  a.hand_drop = 0.360 * h;
  a.asis_width = 0.135 * h;
  a.psis_width = 0.050 * h;
  a.asis_forward = 0.040 * h;
  a.psis_back = 0.055 * h;
  a.asis_up = 0.035 * h;
  a.psis_up = 0.050 * h;
  a.toe_forward = 0.70 * 0.152 * h;
  a.toe_height = 0.020 * h;
  a.stance_width = 0.110 * h;
  a.head_front = 0.055 * h;
  a.head_back = 0.055 * h;
  a.head_half_width = 0.035 * h;
  a.head_up = 0.085 * h;
  return a;
}

Participant make_participant(uint64_t seed, int index, Hand dominant_hand) {
  RandomStream rng(derive_stream_seed(seed, kParticipantStream, static_cast<uint64_t>(index)));
  Participant p;
  p.index = index;
  char id[16];
  std::snprintf(id, sizeof id, "P%02d", index + 1);
  p.id = id;
  p.dominant_hand = dominant_hand;

  // Stature of young adults of both sexes: mean 1.72 m, sd 0.09 m, kept to 1.55-1.90 m.
  const double stature = rng.truncated_normal(1.72, 0.09, 1.55, 1.90);
  Anthropometry& b = p.body;
  b = mean_anthropometry(stature);
  // Personal proportions: every fraction deviates by ~2 % (segment lengths), widths by ~4 %.
  auto vary = [&](double& v, double sd) { v *= rng.truncated_normal(1.0, sd, 1.0 - 2.5 * sd, 1.0 + 2.5 * sd); };
  vary(b.shoulder_height, 0.01);
  vary(b.hip_height, 0.02);
  vary(b.lumbar_height, 0.015);
  b.c7_height = std::max(b.c7_height, b.shoulder_height + 0.01 * stature);
  vary(b.shoulder_width, 0.04);
  vary(b.c7_depth, 0.10);
  vary(b.arm_reach, 0.02);
  vary(b.hand_drop, 0.02);
  b.hand_drop = std::min(b.hand_drop, 0.95 * b.arm_reach);
  vary(b.asis_width, 0.05);
  vary(b.psis_width, 0.10);
  vary(b.asis_forward, 0.08);
  vary(b.psis_back, 0.08);
  vary(b.toe_forward, 0.03);
  vary(b.stance_width, 0.12);
  vary(b.head_front, 0.05);
  vary(b.head_back, 0.05);
  vary(b.head_half_width, 0.05);

  MotorStyle& s = p.style;
  // Between-person differences in movement speed are large (sd 11 %), larger
  // than the effect of the object's weight (see trial_plan.cpp). The mean
  // of 1.08 puts the hand movements' durations and peak speeds within a KS
  // distance of 0.25 of the real ones (trial_simulator_test.cpp).
  s.tempo = std::clamp(1.08 * rng.log_normal_factor(0.11), 0.78, 1.30);
  s.time_to_peak = rng.truncated_normal(0.40, 0.035, 0.30, 0.50);
  s.sharpness = rng.truncated_normal(4.6, 0.5, 3.4, 6.0);
  s.reach_flexion_deg = rng.truncated_normal(8.0, 4.0, 0.0, 18.0);
  s.carry_flexion_deg = rng.truncated_normal(10.0, 4.0, 2.0, 20.0);
  s.pelvis_turn_share = rng.uniform(0.5, 0.8);
  s.step_turn_deg = rng.uniform(32.0, 55.0);
  s.step_duration_s = rng.truncated_normal(0.45, 0.05, 0.35, 0.6);
  s.lead_with_turn_side_foot = rng.bernoulli(0.65);
  s.stand_distance = rng.truncated_normal(0.335, 0.015, 0.30, 0.37);
  s.lift_height_m = rng.truncated_normal(0.12, 0.015, 0.08, 0.16);
  s.carry_radius = rng.truncated_normal(0.18, 0.015, 0.15, 0.22);
  s.head_lead_s = rng.truncated_normal(0.20, 0.05, 0.10, 0.30);
  s.head_pitch_down_deg = rng.truncated_normal(25.0, 3.0, 16.0, 34.0);
  s.sway_m = rng.truncated_normal(0.002, 0.0007, 0.0005, 0.004);
  s.hand_arc_m = rng.truncated_normal(0.04, 0.01, 0.015, 0.07);

  s.arm_swing_m = rng.truncated_normal(0.02, 0.01, 0.0, 0.05);
  s.bowl_watch = rng.normal(0.0, 0.3);
  s.steadying_rate = rng.uniform(0.05, 0.9);
  s.handoff_to_dominant = rng.truncated_normal(0.35, 0.12, 0.15, 0.65);
  s.handoff_to_other = rng.truncated_normal(0.8, 0.05, 0.65, 0.85);
  s.soft_tissue_m = rng.truncated_normal(0.025, 0.008, 0.01, 0.045);
  s.joint_hold_s = rng.uniform(0.0, 0.9);
  s.partial_bimanual_rate = rng.uniform(0.05, 0.9);
  // Strategy random effects (strategy_model.h).
  p.preference.bimanual = rng.normal(0.0, 0.9);
  p.preference.handoff = rng.normal(0.0, 0.7);
  p.preference.dominance = rng.normal(0.0, 0.5);
  p.cues = draw_cue_expression(rng);
  return p;
}

std::vector<Participant> make_participants(uint64_t seed, int count) {
  std::vector<Participant> out;
  if (count <= 0) return out;
  RandomStream rng(derive_stream_seed(seed, kHandednessStream));
  const int lefties = std::min(count, static_cast<int>(std::floor(0.10 * count + rng.uniform())));
  std::vector<int> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  std::vector<bool> left(static_cast<std::size_t>(count), false);
  for (int i = 0; i < lefties; ++i) left[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = true;
  out.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i)
    out.push_back(make_participant(seed, i, left[static_cast<std::size_t>(i)] ? Hand::kLeft : Hand::kRight));
  return out;
}

}  // namespace motion::sim
