#include "core/sim/strategy.h"

#include <stdexcept>

namespace motion::sim {

GripPlan grip_plan(Strategy s) {
  const Grip left{true, false}, right{false, true}, both{true, true};
  switch (s) {
    case Strategy::kA:
      return {left, left};  // unimanual left
    case Strategy::kB:
      return {right, right};  // unimanual right
    case Strategy::kC:
      return {left, right};  // left-to-right hand-off
    case Strategy::kD:
      return {right, left};  // right-to-left hand-off
    case Strategy::kE:
      return {left, both};  // left hand to bimanual
    case Strategy::kF:
      return {right, both};  // right hand to bimanual
    case Strategy::kG:
      return {both, both};  // bimanual
    case Strategy::kH:
      return {both, right};  // bimanual to right hand
    case Strategy::kI:
      break;  // bimanual to left hand
  }
  return {both, left};
}

char strategy_letter(Strategy s) { return static_cast<char>('A' + static_cast<int>(s)); }

std::string strategy_label(Strategy s) { return std::string(1, strategy_letter(s)); }

Strategy strategy_from_label(const std::string& label) {
  if (label.size() == 1 && label[0] >= 'A' && label[0] <= 'I') return static_cast<Strategy>(label[0] - 'A');
  throw std::invalid_argument("unknown strategy label '" + label + "' (A ... I)");
}

const std::array<Strategy, kStrategyCount>& all_strategies() {
  static const std::array<Strategy, kStrategyCount> v = {Strategy::kA, Strategy::kB, Strategy::kC,
                                                         Strategy::kD, Strategy::kE, Strategy::kF,
                                                         Strategy::kG, Strategy::kH, Strategy::kI};
  return v;
}

std::vector<Strategy> neighbouring_strategies(Strategy s) {
  const GripPlan g = grip_plan(s);
  std::vector<Strategy> out;
  for (Strategy other : all_strategies()) {
    const GripPlan o = grip_plan(other);
    const int differences = (o.first == g.first ? 0 : 1) + (o.second == g.second ? 0 : 1);
    if (differences == 1) out.push_back(other);
  }
  return out;
}

}  // namespace motion::sim
