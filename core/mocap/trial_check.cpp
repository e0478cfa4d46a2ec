#include "core/mocap/trial_check.h"

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "core/mocap/reader_limits.h"

namespace motion {

void check_trial_for_writing(const Trial& trial, std::string_view format) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument(std::string(format) + " writer: trial '" + trial.id + "': " + what);
  };
  if (!std::isfinite(trial.frame_rate_hz) || trial.frame_rate_hz <= 0) {
    fail("frame rate " + std::to_string(trial.frame_rate_hz) + " Hz is not a positive number");
  }
  const int64_t markers = trial.markers();
  if (markers < 1 || markers > kMaxMocapMarkers) {
    fail(std::to_string(markers) + " markers (1 to " + std::to_string(kMaxMocapMarkers) + " can be written)");
  }
  if (trial.frames < 1 || trial.frames > kMaxMocapFrames) {
    fail(std::to_string(trial.frames) + " frames (1 to " + std::to_string(kMaxMocapFrames) + " can be written)");
  }
  if (trial.frames * markers * 3 > kMaxMocapCoordinates) {
    fail(std::to_string(trial.frames) + " frames x " + std::to_string(markers) + " markers is more than " +
         std::to_string(kMaxMocapCoordinates) + " coordinates");
  }
  if (static_cast<int64_t>(trial.positions.size()) != trial.frames * markers * 3) {
    fail("positions has " + std::to_string(trial.positions.size()) +
         " values, expected frames x markers x 3 = " + std::to_string(trial.frames * markers * 3));
  }
  std::set<std::string> seen;
  for (const std::string& name : trial.marker_names) {
    if (name.empty()) fail("a marker name is empty");
    if (name.front() == ' ' || name.back() == ' ' || name.front() == '\t' || name.back() == '\t') {
      fail("marker name '" + name + "' starts or ends with white space (the readers trim it)");
    }
    for (const char c : name) {
      const auto u = static_cast<unsigned char>(c);
      if (c == ':' || c == ',' || u < 0x20 || u == 0x7f) {
        fail("marker name '" + name + "' contains a ':', ',' or control character");
      }
    }
    if (!seen.insert(name).second) fail("marker name '" + name + "' appears twice");
  }
  for (std::size_t i = 0; i < trial.positions.size(); ++i) {
    if (std::isinf(trial.positions[i])) {
      const auto per_frame = static_cast<std::size_t>(markers * 3);
      fail("position of marker '" + trial.marker_names[(i % per_frame) / 3] + "' in frame " +
           std::to_string(i / per_frame) + " is infinite (gaps are NaN)");
    }
  }
}

}  // namespace motion
