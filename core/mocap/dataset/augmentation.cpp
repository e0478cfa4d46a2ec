// Translation, scaling and rotation augmentation of trials; the method, the
// order of the transformations, the sign convention and the copy scheme are
// described in augmentation.h (report chapter 5.3).
#include "core/mocap/dataset/augmentation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace motion {
namespace {

constexpr const char* kShoulders[] = {"LSHO", "RSHO"};
constexpr const char* kWaist[] = {"LASI", "RASI", "LPSI", "RPSI"};

void validate(const AugmentationOptions& o) {
  if (!(o.translate_max_m >= 0)) throw std::invalid_argument("augmentation: translate_max_m must be >= 0");
  if (!(o.scale_min > 0) || !(o.scale_max >= o.scale_min))
    throw std::invalid_argument("augmentation: need 0 < scale_min <= scale_max");
  if (!(o.rotate_max_deg >= o.rotate_min_deg))
    throw std::invalid_argument("augmentation: need rotate_min_deg <= rotate_max_deg");
  if (o.copies < 1) throw std::invalid_argument("augmentation: copies must be >= 1");
}

int64_t require_marker(const Trial& t, const char* name, const char* why) {
  const int64_t m = t.marker_index(name);
  if (m < 0)
    throw std::invalid_argument(std::string("augmentation: trial '") + t.id + "' has no " + name + " marker (" + why +
                                ")");
  return m;
}

}  // namespace

AugmentationParams draw_augmentation(Rng& rng, const AugmentationOptions& o) {
  validate(o);
  // Always five draws, in this order (see augmentation.h).
  const double dx = uniform_real(rng, -o.translate_max_m, o.translate_max_m);
  const double dy = uniform_real(rng, -o.translate_max_m, o.translate_max_m);
  const double s = uniform_real(rng, o.scale_min, o.scale_max);
  const double deg = uniform_real(rng, o.rotate_min_deg, o.rotate_max_deg);
  const bool negative = uniform01(rng) < 0.5;
  AugmentationParams p;
  if (o.translate) {
    p.dx_m = dx;
    p.dy_m = dy;
  }
  if (o.scale) p.scale = s;
  p.scale_about_floor = o.scale_about_floor;
  if (o.rotate) p.angle_rad = (o.rotate_both_directions && negative ? -deg : deg) * std::numbers::pi / 180.0;
  return p;
}

Eigen::Vector2d rotation_pivot(const Trial& trial) {
  const int64_t bowl = require_marker(trial, "BOWL", "the rotation pivot");
  for (int64_t f = 0; f < trial.frames; ++f)
    if (trial.present(f, bowl)) return {trial.at(f, bowl, 0), trial.at(f, bowl, 1)};
  throw std::invalid_argument("augmentation: trial '" + trial.id + "' has no BOWL sample (the rotation pivot)");
}

std::vector<Eigen::Vector3d> scale_centres(const Trial& trial) {
  int64_t sh[2], wa[4];
  for (int i = 0; i < 2; ++i) sh[i] = require_marker(trial, kShoulders[i], "the scaling centre");
  for (int i = 0; i < 4; ++i) wa[i] = require_marker(trial, kWaist[i], "the scaling centre");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector3d> c(static_cast<std::size_t>(trial.frames), Eigen::Vector3d::Constant(nan));
  std::vector<char> have(static_cast<std::size_t>(trial.frames), 0);
  bool any = false;
  for (int64_t f = 0; f < trial.frames; ++f) {
    bool ok = true;
    for (int64_t m : sh) ok = ok && trial.present(f, m);
    for (int64_t m : wa) ok = ok && trial.present(f, m);
    if (!ok) continue;
    Eigen::Vector3d shoulder = Eigen::Vector3d::Zero(), hip = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a) {
      for (int64_t m : sh) shoulder[a] += trial.at(f, m, a) / 2.0;
      for (int64_t m : wa) hip[a] += trial.at(f, m, a) / 4.0;
    }
    c[static_cast<std::size_t>(f)] = 0.5 * (shoulder + hip);
    have[static_cast<std::size_t>(f)] = 1;
    any = true;
  }
  if (!any)
    throw std::invalid_argument(
        "augmentation: trial '" + trial.id +
        "' has no frame with LSHO, RSHO, LASI, RASI, LPSI and RPSI all present (scaling centre)");
  // Frames without a centre take the nearest frame's (the earlier one on a tie):
  // a forward and a backward sweep of the distance to the last frame with one.
  const int64_t n = trial.frames;
  std::vector<int64_t> prev(static_cast<std::size_t>(n), -1), next(static_cast<std::size_t>(n), -1);
  for (int64_t f = 0, last = -1; f < n; ++f) {
    if (have[static_cast<std::size_t>(f)]) last = f;
    prev[static_cast<std::size_t>(f)] = last;
  }
  for (int64_t f = n - 1, last = -1; f >= 0; --f) {
    if (have[static_cast<std::size_t>(f)]) last = f;
    next[static_cast<std::size_t>(f)] = last;
  }
  std::vector<Eigen::Vector3d> out = c;
  for (int64_t f = 0; f < n; ++f) {
    if (have[static_cast<std::size_t>(f)]) continue;
    const int64_t p = prev[static_cast<std::size_t>(f)], q = next[static_cast<std::size_t>(f)];
    const int64_t src = q < 0 || (p >= 0 && f - p <= q - f) ? p : q;
    out[static_cast<std::size_t>(f)] = c[static_cast<std::size_t>(src)];
  }
  return out;
}

Trial apply_augmentation(const Trial& trial, const AugmentationParams& params,
                         const std::optional<Eigen::Vector2d>& pivot) {
  Trial out = trial;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Normalise partial gaps: a sample with any NaN coordinate is all NaN.
  for (int64_t f = 0; f < out.frames; ++f)
    for (int64_t m = 0; m < out.markers(); ++m)
      if (!out.present(f, m))
        for (int a = 0; a < 3; ++a) out.at(f, m, a) = nan;

  if (params.angle_rad != 0) {
    const Eigen::Vector2d p = pivot ? *pivot : rotation_pivot(trial);
    const double c = std::cos(params.angle_rad), s = std::sin(params.angle_rad);
    for (int64_t f = 0; f < out.frames; ++f)
      for (int64_t m = 0; m < out.markers(); ++m) {
        const double x = out.at(f, m, 0) - p.x(), y = out.at(f, m, 1) - p.y();
        out.at(f, m, 0) = p.x() + c * x - s * y;
        out.at(f, m, 1) = p.y() + s * x + c * y;
      }
  }
  if (params.scale != 1) {
    const std::vector<Eigen::Vector3d> centres = scale_centres(out);
    for (int64_t f = 0; f < out.frames; ++f) {
      Eigen::Vector3d ct = centres[static_cast<std::size_t>(f)];
      if (params.scale_about_floor) ct.z() = 0;
      for (int64_t m = 0; m < out.markers(); ++m)
        for (int a = 0; a < 3; ++a) out.at(f, m, a) = ct[a] + params.scale * (out.at(f, m, a) - ct[a]);
    }
  }
  if (params.dx_m != 0 || params.dy_m != 0) {
    for (int64_t f = 0; f < out.frames; ++f)
      for (int64_t m = 0; m < out.markers(); ++m) {
        out.at(f, m, 0) += params.dx_m;
        out.at(f, m, 1) += params.dy_m;
      }
  }
  return out;
}

std::vector<Trial> augment(const Trial& trial, const AugmentationOptions& options, uint64_t seed,
                           const std::optional<Eigen::Vector2d>& pivot, std::vector<AugmentationParams>* params) {
  validate(options);
  Rng rng(seed);
  std::vector<Trial> copies;
  copies.reserve(static_cast<std::size_t>(options.copies));
  for (int k = 0; k < options.copies; ++k) {
    if (k == 0 && options.keep_original) {
      copies.push_back(apply_augmentation(trial, AugmentationParams{}, pivot));
      if (params) params->push_back(AugmentationParams{});
      continue;
    }
    const AugmentationParams p = draw_augmentation(rng, options);
    copies.push_back(apply_augmentation(trial, p, pivot));
    copies.back().id = trial.id + "#aug" + std::to_string(k);
    if (params) params->push_back(p);
  }
  return copies;
}

std::vector<Trial> augment_all(const std::vector<Trial>& trials, const AugmentationOptions& options, uint64_t seed,
                               const std::vector<Eigen::Vector2d>& pivots) {
  if (!pivots.empty() && pivots.size() != trials.size())
    throw std::invalid_argument("augment_all: " + std::to_string(pivots.size()) + " pivots for " +
                                std::to_string(trials.size()) + " trials");
  std::vector<Trial> out;
  out.reserve(trials.size() * static_cast<std::size_t>(std::max(options.copies, 0)));
  for (std::size_t i = 0; i < trials.size(); ++i) {
    std::optional<Eigen::Vector2d> pivot;
    if (!pivots.empty()) pivot = pivots[i];
    for (Trial& t : augment(trials[i], options, derive_seed(seed, i), pivot)) out.push_back(std::move(t));
  }
  return out;
}

}  // namespace motion
