#include "server/convert.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/mocap/naming/markers.h"
#include "core/mocap/naming/subject_prefix.h"
#include "core/mocap/preprocessing/irregular_sampling.h"
#include "server/capture_file.h"
#include "server/client_text.h"
#include "server/request_error.h"

namespace motion::server {
namespace {

constexpr std::size_t kMaxMarkerNameBytes = 128;

std::vector<std::string> canonical_names() { return {kMarkerNames.begin(), kMarkerNames.end()}; }

PointSet point_set_of(const v1::Sequence& s, const std::string& field) {
  try {
    return parse_point_set(s.point_set());
  } catch (const std::invalid_argument&) {
    throw invalid_argument(field + ".point_set: unknown point set '" + client_text(s.point_set()) +
                           "' (markers, kinect-v2, mediapipe-pose)");
  }
}

// Frames [first_frame, first_frame + t.frames) of a sequence's positions into t
// (markers set): the sequence holds exactly frames x markers x 3 values, each
// finite or NaN and within the coordinate limit.
void read_positions(const v1::Sequence& s, const std::string& field, const Limits& limits, uint64_t first_frame,
                    Trial& t) {
  const uint64_t width = static_cast<uint64_t>(t.markers()) * 3u;
  const uint64_t expected = static_cast<uint64_t>(s.frames()) * width;
  if (static_cast<uint64_t>(s.positions_size()) != expected) {
    throw invalid_argument(field + ".positions: " + std::to_string(s.positions_size()) + " values, expected frames x " +
                           "markers x 3 = " + std::to_string(s.frames()) + " x " + std::to_string(t.markers()) +
                           " x 3 = " + std::to_string(expected));
  }
  const uint64_t begin = first_frame * width;
  const uint64_t count = static_cast<uint64_t>(t.frames) * width;
  t.positions.resize(count);
  for (uint64_t k = 0; k < count; ++k) {
    const uint64_t i = begin + k;
    const float v = s.positions(static_cast<int>(i));
    if (std::isinf(v)) {
      throw invalid_argument(field + ".positions[" + std::to_string(i) + "]: infinite value (NaN marks a gap)");
    }
    if (std::abs(v) > limits.max_abs_position_m) {
      throw invalid_argument(field + ".positions[" + std::to_string(i) + "]: " + number_text(v) +
                             " m is beyond the limit of +-" + number_text(limits.max_abs_position_m) + " m");
    }
    t.positions[k] = v;
  }
}

}  // namespace

Trial to_trial(const v1::Sequence& s, const std::string& field, const Limits& limits) {
  if (!std::isfinite(s.frame_rate_hz()) || s.frame_rate_hz() <= 0 || s.frame_rate_hz() > limits.max_frame_rate_hz) {
    throw invalid_argument(field + ".frame_rate_hz: must be in (0, " + number_text(limits.max_frame_rate_hz) +
                           "] Hz, the limit (got " + number_text(s.frame_rate_hz()) + ")");
  }
  if (s.frames() == 0) throw invalid_argument(field + ".frames: must be >= 1");
  if (s.frames() > limits.max_frames) {
    throw invalid_argument(field + ".frames: " + std::to_string(s.frames()) + " frames exceed the limit of " +
                           std::to_string(limits.max_frames));
  }
  if (static_cast<uint32_t>(s.marker_names_size()) > limits.max_markers) {
    throw invalid_argument(field + ".marker_names: " + std::to_string(s.marker_names_size()) +
                           " markers exceed the limit of " + std::to_string(limits.max_markers));
  }
  Trial t;
  t.id = s.id().empty() ? field : client_text(s.id());
  t.frame_rate_hz = s.frame_rate_hz();
  t.frames = s.frames();
  const PointSet set = point_set_of(s, field);
  if (s.marker_names_size() == 0) {
    t.marker_names = set == PointSet::kMarkers ? canonical_names() : point_set_names(set);
  } else {
    std::set<std::string> seen;
    for (int i = 0; i < s.marker_names_size(); ++i) {
      const std::string name(strip_subject_prefix(s.marker_names(i)));
      const std::string where = field + ".marker_names[" + std::to_string(i) + "]";
      if (name.empty()) throw invalid_argument(where + ": empty marker name");
      if (name.size() > kMaxMarkerNameBytes) {
        throw invalid_argument(where + ": a name of " + std::to_string(name.size()) + " bytes exceeds the limit of " +
                               std::to_string(kMaxMarkerNameBytes));
      }
      if (!seen.insert(name).second) {
        throw invalid_argument(where + ": marker '" + client_text(name) + "' is listed twice");
      }
      t.marker_names.push_back(name);
    }
  }
  read_positions(s, field, limits, 0, t);
  return t;
}

RawInput to_raw_input(const v1::Sequence& s, const std::string& field, const Limits& limits,
                      const MarkerAliases& aliases) {
  const bool file = s.has_file();
  RawInput in{file ? trial_from_capture_file(s, field, limits) : to_trial(s, field, limits), aliases};
  if (!file && s.timestamps_s_size() != 0) {
    IrregularSamplingOptions o;
    o.max_frames = static_cast<int64_t>(limits.max_frames);
    try {
      in.trial = resample_to_nominal_rate(in.trial, {s.timestamps_s().begin(), s.timestamps_s().end()}, o);
    } catch (const std::invalid_argument& e) {
      throw invalid_argument(field + "." + e.what());
    }
  }
  const PointSet set = point_set_of(s, field);
  if (set == PointSet::kMarkers) return in;
  try {
    in.trial = canonical_from_joints(in.trial, set, aliases);
  } catch (const std::invalid_argument& e) {
    throw invalid_argument(field + "." + e.what());
  }
  in.aliases.clear();  // applied: the trial is on the canonical 16
  in.point_set = set;
  return in;
}

Trial to_stream_header(const v1::Sequence& s, const std::string& field, const Limits& limits) {
  v1::Sequence names_only;
  names_only.set_frame_rate_hz(s.frame_rate_hz());
  *names_only.mutable_marker_names() = s.marker_names();
  names_only.set_id(s.id());
  names_only.set_point_set(s.point_set());
  names_only.set_frames(1);
  const PointSet set = point_set_of(s, field);
  const int unnamed = set == PointSet::kMarkers ? kMarkerCount : static_cast<int>(point_set_names(set).size());
  const int markers = s.marker_names_size() == 0 ? unnamed : s.marker_names_size();
  names_only.mutable_positions()->Resize(std::min(markers, static_cast<int>(limits.max_markers) + 1) * 3, 0.0f);
  Trial header = to_trial(names_only, field, limits);
  header.frames = 0;
  header.positions.clear();
  return header;
}

Trial to_stream_chunk(const v1::Sequence& s, const std::string& field, const Limits& limits, const Trial& header,
                      uint64_t first_frame, uint64_t max_frames) {
  if (s.frames() > limits.max_frames) {
    throw invalid_argument(field + ".frames: " + std::to_string(s.frames()) + " frames exceed the limit of " +
                           std::to_string(limits.max_frames));
  }
  const uint64_t frames = first_frame >= s.frames() ? 0 : std::min<uint64_t>(max_frames, s.frames() - first_frame);
  Trial t = Trial::empty(header.marker_names, static_cast<int64_t>(frames), header.frame_rate_hz);
  t.id = header.id;
  read_positions(s, field, limits, first_frame, t);
  return t;
}

Trial to_sampled_window(const v1::Sequence& s, const std::string& field, const Limits& limits, int64_t frames) {
  if (s.has_file()) {
    throw invalid_argument(field + ".file: a sampled window is sent as positions (files are read as raw trials)");
  }
  if (s.frames() != static_cast<uint64_t>(frames)) {
    throw invalid_argument(field + ".frames: a sampled window has exactly " + std::to_string(frames) + " frames (got " +
                           std::to_string(s.frames()) + ")");
  }
  if (s.marker_names_size() != 0) {
    const std::vector<std::string> names = canonical_names();
    bool same = s.marker_names_size() == kMarkerCount;
    for (int i = 0; same && i < kMarkerCount; ++i) same = s.marker_names(i) == names[static_cast<std::size_t>(i)];
    if (!same) {
      throw invalid_argument(field +
                             ".marker_names: a sampled window has the canonical 16 markers in order (or none named)");
    }
  }
  Trial t = to_trial(s, field, limits);
  for (std::size_t i = 0; i < t.positions.size(); ++i) {
    if (std::isnan(t.positions[i])) {
      throw invalid_argument(field + ".positions[" + std::to_string(i) + "]: a sampled window may not have gaps (NaN)");
    }
  }
  return t;
}

v1::Sequence to_sequence(const Trial& t) {
  v1::Sequence s;
  s.set_id(t.id);
  s.set_frame_rate_hz(t.frame_rate_hz);
  s.set_frames(static_cast<uint32_t>(t.frames));
  for (const auto& name : t.marker_names) s.add_marker_names(name);
  s.mutable_positions()->Reserve(static_cast<int>(t.positions.size()));
  for (double v : t.positions) s.add_positions(static_cast<float>(v));
  return s;
}

MarkerAliases overlay_marker_aliases(const MarkerAliases& server,
                                     const google::protobuf::Map<std::string, std::string>& request,
                                     const std::string& field) {
  constexpr std::size_t kMaxAliases = 64;
  if (request.size() > kMaxAliases) {
    throw invalid_argument(field + ": " + std::to_string(request.size()) + " entries exceed the limit of " +
                           std::to_string(kMaxAliases));
  }
  MarkerAliases aliases = server;
  for (const auto& [lab, canonical] : request) {
    const std::string where = field + "['" + client_text(lab) + "']";
    if (lab.empty()) throw invalid_argument(field + ": an empty lab marker name");
    if (std::find(kMarkerNames.begin(), kMarkerNames.end(), canonical) == kMarkerNames.end()) {
      throw invalid_argument(where + ": '" + client_text(canonical) +
                             "' is not one of the canonical 16 markers (LFHD ... BOWL)");
    }
    aliases[std::string(strip_subject_prefix(lab))] = canonical;
  }
  return aliases;
}

}  // namespace motion::server
