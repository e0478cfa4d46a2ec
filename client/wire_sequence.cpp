#include "client/wire_sequence.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/naming/markers.h"
#include "core/mocap/naming/point_sets.h"
#include "core/mocap/naming/subject_prefix.h"

namespace motion::client {

namespace v1 = motion::v1;

v1::Sequence to_sequence(const Trial& t, const std::string& point_set) {
  const PointSet set = parse_point_set(point_set);
  const std::vector<std::string>& tracker = point_set_names(set);
  const auto known = [&](const std::string& name) {
    return set == PointSet::kMarkers ? std::find(kMarkerNames.begin(), kMarkerNames.end(), name) != kMarkerNames.end()
                                     : std::find(tracker.begin(), tracker.end(), name) != tracker.end();
  };
  v1::Sequence s;
  if (set != PointSet::kMarkers) s.set_point_set(point_set);
  s.set_id(t.id);
  s.set_frame_rate_hz(t.frame_rate_hz);
  s.set_frames(static_cast<uint32_t>(t.frames));
  std::vector<int64_t> columns;
  for (int64_t m = 0; m < t.markers(); ++m) {
    const std::string name(strip_subject_prefix(t.marker_names[static_cast<std::size_t>(m)]));
    const bool canonical = known(name);
    bool seen = false;
    for (const auto& n : s.marker_names()) seen = seen || n == name;
    if (canonical && !seen) {
      columns.push_back(m);
      s.add_marker_names(name);
    }
  }
  if (columns.empty()) {
    throw std::runtime_error(
        "trial '" + t.id + "' has none of the " +
        (set == PointSet::kMarkers ? std::string("canonical 16 markers (LFHD ... BOWL)") : "points of " + point_set));
  }
  for (int64_t f = 0; f < t.frames; ++f)
    for (int64_t m : columns)
      for (int a = 0; a < 3; ++a) s.add_positions(static_cast<float>(t.at(f, m, a)));
  for (const double time : t.timestamps_s) s.add_timestamps_s(time);
  return s;
}

Trial to_trial(const v1::Sequence& s) {
  Trial t;
  t.id = s.id();
  t.frame_rate_hz = s.frame_rate_hz();
  t.frames = s.frames();
  for (const auto& n : s.marker_names()) t.marker_names.push_back(n);
  if (t.marker_names.empty()) t.marker_names.assign(kMarkerNames.begin(), kMarkerNames.end());
  t.positions.assign(s.positions().begin(), s.positions().end());
  return t;
}

}  // namespace motion::client
