// The label vocabulary of ../shared/spec/markers.md ("Labels of a trial").
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace motion {

inline const std::vector<std::string>& size_labels() {
  static const std::vector<std::string> v = {"S", "M", "L", "XL"};
  return v;
}
inline const std::vector<std::string>& weight_labels() {
  static const std::vector<std::string> v = {"heavy", "heavier", "heaviest"};
  return v;
}
inline const std::vector<std::string>& balance_labels() {
  static const std::vector<std::string> v = {"balanced", "unbalanced"};
  return v;
}
inline const std::vector<std::string>& orientation_labels() {
  static const std::vector<std::string> v = {"facing", "left", "right"};
  return v;
}
inline const std::vector<std::string>& strategy_labels() {
  static const std::vector<std::string> v = {"A", "B", "C", "D", "E", "F", "G", "H", "I"};
  return v;
}
// The strategy's group: "unimanual" (A, B), "hand-off" (C, D) or "bimanual"
// (both hands at some point: E, F, G, H, I); "" for anything else.
std::string strategy_group(std::string_view strategy);
// Object mass in kilograms for a weight label (heavy 0.64, heavier 1.14, heaviest 1.64).
double weight_kg(std::string_view weight);
// Bowl diameter and height in metres for a size label.
struct BowlSize {
  double diameter_m;
  double height_m;
};
BowlSize bowl_size(std::string_view size);

inline bool is_one_of(const std::string& value, const std::vector<std::string>& allowed) {
  for (const auto& a : allowed)
    if (a == value) return true;
  return false;
}

}  // namespace motion
