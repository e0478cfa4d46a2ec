#include "core/animation/foot_locking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace motion {
namespace {

struct Run {
  std::size_t first, last;  // inclusive
};

std::vector<Run> planted_runs(const FootContacts& contacts, std::size_t side) {
  std::vector<Run> runs;
  for (std::size_t f = 0; f < contacts.size(); ++f) {
    if (!contacts[f][side]) continue;
    if (!runs.empty() && runs.back().last + 1 == f) {
      runs.back().last = f;
    } else {
      runs.push_back({f, f});
    }
  }
  return runs;
}

}  // namespace

FootContacts detect_foot_contacts(const ToeTrack& toes) {
  FootContacts contacts(toes.size(), {false, false});
  for (std::size_t side = 0; side < 2; ++side) {
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& t : toes) lowest = std::min(lowest, t[side].y());
    for (std::size_t f = 0; f < toes.size(); ++f) contacts[f][side] = toes[f][side].y() <= lowest + kPlantedWithinM;
  }
  return contacts;
}

void lock_planted_toes(ToeTrack& toes, const FootContacts& contacts, double frame_rate_hz) {
  if (toes.size() != contacts.size()) throw std::invalid_argument("foot locking: toes and contacts differ in length");
  if (!(frame_rate_hz > 0)) throw std::invalid_argument("foot locking: frame_rate_hz must be > 0");
  const double blend_frames = std::max(1.0, kFootLockBlendS * frame_rate_hz);
  const auto n = static_cast<double>(toes.size());
  for (std::size_t side = 0; side < 2; ++side) {
    const std::vector<Run> runs = planted_runs(contacts, side);
    // Each frame's weight towards its nearest run's lock (1 inside a run).
    std::vector<double> weight(toes.size(), 0.0);
    std::vector<Eigen::Vector2d> lock(toes.size(), Eigen::Vector2d::Zero());
    for (const Run& run : runs) {
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (std::size_t f = run.first; f <= run.last; ++f) mean += Eigen::Vector2d(toes[f][side].x(), toes[f][side].z());
      mean /= static_cast<double>(run.last - run.first + 1);
      const double from = std::max(0.0, static_cast<double>(run.first) - blend_frames);
      const double to = std::min(n - 1, static_cast<double>(run.last) + blend_frames);
      for (auto f = static_cast<std::size_t>(from); f <= static_cast<std::size_t>(to); ++f) {
        const double x = static_cast<double>(f);
        const double outside = x < static_cast<double>(run.first)  ? static_cast<double>(run.first) - x
                               : x > static_cast<double>(run.last) ? x - static_cast<double>(run.last)
                                                                   : 0.0;
        const double w = std::clamp(1.0 - outside / blend_frames, 0.0, 1.0);
        if (w > weight[f]) weight[f] = w, lock[f] = mean;
      }
    }
    for (std::size_t f = 0; f < toes.size(); ++f) {
      Eigen::Vector3d& t = toes[f][side];
      // Smoothstep easing: no kink where the blend starts.
      const double w = weight[f] * weight[f] * (3 - 2 * weight[f]);
      t.x() += w * (lock[f].x() - t.x());
      t.z() += w * (lock[f].y() - t.z());
    }
  }
}

}  // namespace motion
