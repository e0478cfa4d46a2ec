// A figure in motion-lab's JSON: the number, or null when it is not finite
// (NaN: not measured, e.g. no held-out motions).
#pragma once

#include <cmath>

namespace motion::lab {

template <typename Json>
Json json_number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

}  // namespace motion::lab
