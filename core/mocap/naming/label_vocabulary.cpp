#include "core/mocap/naming/label_vocabulary.h"

#include <stdexcept>
#include <string>

namespace motion {

std::string strategy_group(std::string_view strategy) {
  if (strategy == "A" || strategy == "B") return "unimanual";
  if (strategy == "C" || strategy == "D") return "hand-off";
  for (std::string_view s : {"E", "F", "G", "H", "I"})
    if (strategy == s) return "bimanual";
  return "";
}

double weight_kg(std::string_view weight) {
  if (weight == "heavy") return 0.64;
  if (weight == "heavier") return 1.14;
  if (weight == "heaviest") return 1.64;
  throw std::invalid_argument("unknown weight label '" + std::string(weight) + "' (heavy, heavier, heaviest)");
}

BowlSize bowl_size(std::string_view size) {
  if (size == "S") return {0.122, 0.061};
  if (size == "M") return {0.202, 0.090};
  if (size == "L") return {0.280, 0.130};
  if (size == "XL") return {0.360, 0.179};
  throw std::invalid_argument("unknown size label '" + std::string(size) + "' (S, M, L, XL)");
}

}  // namespace motion
