#include "core/animation/rotation_track.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motion {

RotationTrack::RotationTrack(std::vector<Eigen::Quaterniond> keys, double step) : keys_(std::move(keys)), step_(step) {
  if (keys_.empty()) throw std::invalid_argument("rotation track: no key");
  if (!(step > 0) || !std::isfinite(step)) throw std::invalid_argument("rotation track: step must be > 0");
  for (auto& q : keys_) q.normalize();
}

Eigen::Quaterniond RotationTrack::operator()(double t) const {
  const std::size_t n = keys_.size();
  if (n == 1) return keys_[0];
  const double x = std::clamp(t / step_, 0.0, static_cast<double>(n - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(x), n - 2);
  // Eigen's slerp takes the shorter arc.
  return keys_[i].slerp(x - static_cast<double>(i), keys_[i + 1]).normalized();
}

}  // namespace motion
