// What every reader promises about a trial it returns (a violation is a
// finding: the harness traps). Shared by the libFuzzer harnesses.
#pragma once

#include <cmath>
#include <cstdlib>

#include "core/mocap/trial.h"

namespace motion::fuzz {

inline void require(bool ok) {
  if (!ok) __builtin_trap();
}

inline void check_trial(const Trial& t) {
  require(t.frames >= 0);
  require(static_cast<int64_t>(t.marker_names.size()) == t.markers());
  require(t.positions.size() == static_cast<std::size_t>(t.frames * t.markers() * 3));
  require(t.frame_rate_hz > 0 && std::isfinite(t.frame_rate_hz));
  for (const double v : t.positions) require(!std::isinf(v));  // NaN marks a gap
}

}  // namespace motion::fuzz
