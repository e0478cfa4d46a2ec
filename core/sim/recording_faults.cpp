#include "core/sim/recording_faults.h"

#include <algorithm>
#include <cmath>

#include "core/mocap/naming/markers.h"

namespace motion::sim {
namespace {

constexpr int kC7 = 4;
constexpr int kLeftHand = 11, kRightHand = 12, kBowl = 15;

int64_t frame_at(const TrialPlan& plan, double t) {
  return std::clamp<int64_t>(static_cast<int64_t>(std::llround(t * plan.rate_hz)), 0, plan.frames - 1);
}

void add_gap(TrialPlan& plan, int marker, int64_t first, int64_t frames) {
  first = std::clamp<int64_t>(first, 0, plan.frames - 1);
  frames = std::clamp<int64_t>(frames, 1, plan.frames - first);
  plan.gaps.push_back(MarkerGap{marker, first, frames});
}

// Short gaps (< 0.1 s) on random markers at random times.
void add_scattered_gaps(TrialPlan& plan, bool c7_missing, RandomStream& rng) {
  const int64_t max_len = static_cast<int64_t>(std::ceil(0.1 * plan.rate_hz - 1e-9)) - 1;
  if (max_len < 1) return;
  const int64_t min_len = std::min<int64_t>(2, max_len);
  const int n = 1 + static_cast<int>(rng.below(3));
  for (int i = 0; i < n; ++i) {
    int marker = 0;
    do {
      marker = static_cast<int>(rng.below(kMarkerCount));
    } while (c7_missing && marker == kC7);
    const int64_t frames = min_len + static_cast<int64_t>(rng.below(static_cast<uint64_t>(max_len - min_len + 1)));
    const auto first =
        static_cast<int64_t>(rng.below(static_cast<uint64_t>(std::max<int64_t>(1, plan.frames - frames))));
    add_gap(plan, marker, first, frames);
  }
}

// Gaps on a hand or the bowl near each grasp and release of the hands; at
// most one of them long.
void add_grasp_gaps(TrialPlan& plan, bool long_gap, double rate, RandomStream& rng) {
  std::vector<std::pair<double, int>> events;  // (time, hand marker)
  for (std::size_t h = 0; h < 2; ++h) {
    const HandPlan& hp = plan.hands[h];
    if (!hp.used) continue;
    const int marker = h == 0 ? kLeftHand : kRightHand;
    events.emplace_back(hp.contact, marker);
    events.emplace_back(hp.release, marker);
  }
  if (events.empty()) return;
  const std::size_t long_one = long_gap ? static_cast<std::size_t>(rng.below(events.size())) : events.size();
  for (std::size_t i = 0; i < events.size(); ++i) {
    const bool is_long = i == long_one;
    if (!is_long && !rng.bernoulli(rate)) continue;
    const int marker = rng.bernoulli(0.4) ? kBowl : events[i].second;
    const double length_s = is_long ? rng.uniform(0.2, 0.5) : rng.uniform(0.02, 0.13);
    const double start = events[i].first + rng.uniform(-0.15, 0.1) - 0.5 * length_s;
    add_gap(plan, marker, frame_at(plan, start), std::max<int64_t>(2, std::llround(length_s * plan.rate_hz)));
  }
}

// A swap of a left/right pair or a ghost sample.
void add_glitch(TrialPlan& plan, bool c7_missing, RandomStream& rng) {
  static const int pairs[][2] = {{0, 1}, {2, 3}, {5, 6}, {7, 8}, {9, 10}, {11, 12}, {13, 14}};
  MarkerGlitch g;
  if (rng.bernoulli(0.5)) {
    const auto& pair = pairs[rng.below(std::size(pairs))];
    g.kind = MarkerGlitch::Kind::kSwap;
    g.marker = pair[0];
    g.other = pair[1];
    g.frames = 1 + static_cast<int64_t>(rng.below(6));
  } else {
    g.kind = MarkerGlitch::Kind::kGhost;
    do {
      g.marker = static_cast<int>(rng.below(kMarkerCount));
    } while (c7_missing && g.marker == kC7);
    g.frames = 1 + static_cast<int64_t>(rng.below(3));
    Eigen::Vector3d direction(rng.normal(), rng.normal(), rng.normal());
    g.offset = rng.uniform(0.08, 0.30) * direction.normalized();
  }
  g.first_frame =
      1 + static_cast<int64_t>(rng.below(static_cast<uint64_t>(std::max<int64_t>(1, plan.frames - g.frames - 2))));
  plan.glitches.push_back(g);
}

}  // namespace

void plan_recording_faults(TrialPlan& plan, bool c7_missing, const PlanOptions& options, RandomStream& rng) {
  const bool scattered = rng.bernoulli(options.gap_trial_fraction);
  const bool long_gap = rng.bernoulli(options.long_gap_trial_fraction);
  const bool glitch = rng.bernoulli(options.glitch_trial_fraction);
  if (scattered) add_scattered_gaps(plan, c7_missing, rng);
  add_grasp_gaps(plan, long_gap, options.grasp_gap_rate, rng);
  if (glitch) add_glitch(plan, c7_missing, rng);
  plan.noise_seed = rng.next();
}

}  // namespace motion::sim
