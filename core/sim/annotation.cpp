#include "core/sim/annotation.h"

#include <algorithm>

namespace motion::sim {
namespace {

constexpr double kBrief = 0.35;  // share of the transport under which a hand's part is easy to miss

// Share of the transport (lift-off to placing) in which hand h holds the bowl.
double hold_share(const TrialPlan& plan, std::size_t h) {
  const HandPlan& hp = plan.hands[h];
  const double duration = plan.place_end - plan.lift_start;
  if (!hp.used || !(duration > 0)) return 0.0;
  const double overlap = std::min(hp.release, plan.place_end) - std::max(hp.contact, plan.lift_start);
  return std::clamp(overlap / duration, 0.0, 1.0);
}

Strategy one_handed(std::size_t h) { return h == 0 ? Strategy::kA : Strategy::kB; }

}  // namespace

Strategy apparent_strategy(const TrialPlan& plan, Strategy performed) {
  const std::array<double, 2> share = {hold_share(plan, 0), hold_share(plan, 1)};
  const GripPlan grip = grip_plan(performed);
  if (!grip.changes() && !grip.first.bimanual()) {  // A, B: a steadying touch
    const std::size_t free_hand = grip.first.right ? 0 : 1;
    return plan.hands[free_hand].steadying && share[free_hand] >= kBrief ? Strategy::kG : performed;
  }
  // G, or a change of grip: one hand's part brief, the other's long.
  for (std::size_t h = 0; h < 2; ++h) {
    const std::size_t other = 1 - h;
    if (share[h] > 0 && share[h] < kBrief && share[other] >= 1.0 - kBrief) return one_handed(other);
  }
  return performed;
}

Strategy annotate_strategy(const TrialPlan& plan, Strategy performed, const PlanOptions& options, RandomStream& rng) {
  const double u_ambiguous = rng.uniform(), u_random = rng.uniform();
  const uint64_t pick = rng.next();
  const Strategy looks = apparent_strategy(plan, performed);
  if (looks != performed && u_ambiguous < options.ambiguous_label_rate) return looks;
  if (u_random < options.label_noise) {
    const std::vector<Strategy> near = neighbouring_strategies(performed);
    if (!near.empty()) return near[pick % near.size()];
  }
  return performed;
}

}  // namespace motion::sim
