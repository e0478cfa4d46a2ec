// A synthetic object-transport trial with a known motion window, for tests and
// demos: the 16 canonical markers of a stick figure that stands still, carries
// the bowl from one table to the other between move_start_s and move_end_s,
// and stands still again (the shape of the study's trials, report chapter 4.1).
//
// The bowl follows a minimum-jerk path (s = 10 u^3 - 15 u^4 + 6 u^5 of the
// normalised time u, zero speed and acceleration at both ends) from bowl_start
// to bowl_end, lifted by lift_m * sin^2(pi u) on the way (also still at both
// ends); the hands hold the
// bowl's rim; the rest of the body keeps a fixed posture and moves with the
// bowl, `body_behind_m` behind it in x. Every coordinate gets Gaussian noise
// of noise_m (Box-Muller on the portable draws of random_draws.h, so a seed
// gives the same trial everywhere). Positions are evaluated at t = f / rate,
// so different rates sample the same motion.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "core/mocap/trial.h"

namespace motion {

struct SyntheticCarryOptions {
  std::string id = "synthetic";
  double rate_hz = 119.88;
  double duration_s = 5.0;  // frames = round(duration_s * rate_hz)
  double move_start_s = 1.0;
  double move_end_s = 3.5;
  Eigen::Vector3d bowl_start = Eigen::Vector3d(0.6, 0.0, 0.75);
  Eigen::Vector3d bowl_end = Eigen::Vector3d(2.1, 0.4, 0.75);
  double lift_m = 0.10;
  double body_behind_m = 0.35;
  double noise_m = 0.001;  // standard deviation per coordinate
  uint64_t seed = 1;
};

// The bowl's noise-free position at time t.
Eigen::Vector3d synthetic_bowl_position(const SyntheticCarryOptions& options, double t_s);
Trial make_synthetic_carry(const SyntheticCarryOptions& options = {});

}  // namespace motion
