// The study's transport strategies (report chapter 4.1, ../shared/spec/markers.md)
// and which hand(s) hold the bowl in each part of the transport.
//
// "first" is the grip that lifts the bowl, "second" the grip that places it.
// For a hand-off (C, D) both hands hold the bowl for a moment in between; for
// E, F the second hand joins, for H, I one hand lets go during the carry.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace motion::sim {

enum class Strategy { kA = 0, kB, kC, kD, kE, kF, kG, kH, kI };
inline constexpr int kStrategyCount = 9;

struct Grip {
  bool left = false;
  bool right = false;
  bool bimanual() const { return left && right; }
  bool operator==(const Grip&) const = default;
};

struct GripPlan {
  Grip first;   // lifts the bowl
  Grip second;  // places it
  bool changes() const { return !(first == second); }
  // A hand lets go during the carry (C, D, H, I).
  bool releases_mid_carry() const { return (first.left && !second.left) || (first.right && !second.right); }
  // A hand joins during the carry (C, D, E, F).
  bool joins_mid_carry() const { return (second.left && !first.left) || (second.right && !first.right); }
};

GripPlan grip_plan(Strategy s);
char strategy_letter(Strategy s);  // 'A' ... 'I'
std::string strategy_label(Strategy s);
Strategy strategy_from_label(const std::string& label);  // throws std::invalid_argument
const std::array<Strategy, kStrategyCount>& all_strategies();

// The strategies that differ from s in one grip (the lifting or the placing
// one): what an annotator may record instead of s. A: C, E, I; G: E, F, H, I; ...
std::vector<Strategy> neighbouring_strategies(Strategy s);

}  // namespace motion::sim
