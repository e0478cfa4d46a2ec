// Data augmentation of motion trials (report chapter 5.3; chapter 6 uses the
// same augmentations, more copies).
//
// The study's three augmentations, each switchable on its own:
//   - translation along x and y by dx, dy, each uniform in
//     [-translate_max_m, +translate_max_m] (0.20 m, "a random distance of
//     20 cm"); z is unchanged (the floor stays the floor);
//   - scaling by s uniform in [scale_min, scale_max] (0.85-1.15) about a
//     centre point between the shoulders and hips, computed at each time step
//     (figure 5.1): c_t = (shoulder centre + hip centre) / 2 with shoulder
//     centre = mean(LSHO, RSHO), hip centre = mean(LASI, RASI, LPSI, RPSI);
//     p' = c_t + s (p - c_t) for every marker, the bowl included (it is held
//     in the hands). A frame without all six markers uses the centre of the
//     nearest frame that has them. The body's path is kept; its size changes
//     ("simulating more participants of different sizes"). With
//     scale_about_floor the centre is c_t's point on the floor, (c_x, c_y, 0):
//     heights scale too, so markers on the floor stay on it (the study's
//     centre moves the toes through the floor by up to 15 % of the trunk
//     centre's height, about 14 cm, which a generator then learns);
//   - rotation about the vertical (z) axis through the bowl's start position
//     (x, y of the bowl's first present sample) by an angle uniform in
//     [rotate_min_deg, rotate_max_deg] (0-60 degrees, "rotating the motion
//     paths from the bowl starting point randomly by 0-60 degrees").
//     Sign: a positive angle is counter-clockwise seen from above (right-handed
//     about +z), and by default the angle is always positive, as the study
//     states 0-60; rotate_both_directions draws the sign too (+/-60).
// They are applied in the order rotate, scale, translate. For a sampled
// sequence the bowl's first sample is not where the bowl stood on the table,
// so the pivot can be given explicitly (rotation_pivot() of the raw trial).
//
// Copies: a factor of N turns each trial into N trials (the study: 386 -> 3860
// with a factor of 10, 795 -> 21465 with 27). With keep_original (the default)
// copy 0 is the genuine trial itself and copies 1..N-1 are augmented, so the
// training set holds each genuine sample once and exactly N times as many
// samples in total; without it all N copies are augmented. Copy k's id is
// "<id>#aug<k>" (copy 0 of keep_original keeps the id).
//
// Randomness: std::mt19937_64 seeded with the seed, and per copy five raw
// draws in a fixed order (dx, dy, scale, angle, sign) through the portable
// uniform of random_draws.h, whether or not a kind is enabled, so enabling or
// disabling one augmentation does not change the others' values and results
// are identical across platforms. augment_all gives trial i the seed
// derive_seed(seed, i). NaN samples stay NaN (a sample with any NaN
// coordinate comes out all NaN).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/mocap/trial.h"
#include "core/random/random.h"

namespace motion {

struct AugmentationOptions {
  bool translate = true;
  double translate_max_m = 0.20;
  bool scale = true;
  double scale_min = 0.85;
  double scale_max = 1.15;
  bool scale_about_floor = false;  // centre (c_x, c_y, 0) instead of c_t
  bool rotate = true;
  double rotate_min_deg = 0.0;
  double rotate_max_deg = 60.0;
  bool rotate_both_directions = false;
  int copies = 10;            // N: copies per trial
  bool keep_original = true;  // copy 0 is the genuine trial

  static AugmentationOptions classification() { return {}; }  // factor 10 (5.3, 5.5)
  static AugmentationOptions synthesis() {                    // factor 27 (6)
    AugmentationOptions o;
    o.copies = 27;
    return o;
  }
};

// One copy's transformation (identity values for a disabled kind).
struct AugmentationParams {
  double dx_m = 0;
  double dy_m = 0;
  double scale = 1;
  bool scale_about_floor = false;
  double angle_rad = 0;  // counter-clockwise seen from above
};

AugmentationParams draw_augmentation(Rng& rng, const AugmentationOptions& options);

// (x, y) of the first present sample of BOWL; std::invalid_argument when the
// trial has no bowl sample.
Eigen::Vector2d rotation_pivot(const Trial& trial);
// Per-frame scaling centre (see above); std::invalid_argument when no frame has
// all six shoulder and waist markers.
std::vector<Eigen::Vector3d> scale_centres(const Trial& trial);

// Applies one transformation. `pivot` defaults to rotation_pivot(trial); the
// pivot and the scale centres are only needed (and only required to exist)
// when the rotation / scaling is not the identity.
Trial apply_augmentation(const Trial& trial, const AugmentationParams& params,
                         const std::optional<Eigen::Vector2d>& pivot = std::nullopt);

// The N copies of one trial; `params`, when given, receives each copy's
// transformation (identity for the kept original).
std::vector<Trial> augment(const Trial& trial, const AugmentationOptions& options, uint64_t seed,
                           const std::optional<Eigen::Vector2d>& pivot = std::nullopt,
                           std::vector<AugmentationParams>* params = nullptr);

// All trials, N copies each, trial by trial; `pivots`, when not empty, gives one
// pivot per trial (e.g. of the raw trials when augmenting sampled sequences).
std::vector<Trial> augment_all(const std::vector<Trial>& trials, const AugmentationOptions& options, uint64_t seed,
                               const std::vector<Eigen::Vector2d>& pivots = {});

}  // namespace motion
