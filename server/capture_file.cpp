#include "server/capture_file.h"

#include <cmath>
#include <sstream>
#include <string_view>

#include "core/mocap/format_error.h"
#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/vicon_csv.h"
#include "core/mocap/preprocessing/irregular_sampling.h"
#include "server/client_text.h"
#include "server/request_error.h"

namespace motion::server {
namespace {

// The Sequence fields a file replaces; each must be unset beside it.
void check_no_inline_fields(const v1::Sequence& s, const std::string& field) {
  const auto refuse = [&](const char* name) {
    throw invalid_argument(field + "." + name + ": must be unset when " + field +
                           ".file is given (the file holds the trial)");
  };
  if (s.frame_rate_hz() != 0) refuse("frame_rate_hz");
  if (s.marker_names_size() != 0) refuse("marker_names");
  if (s.frames() != 0) refuse("frames");
  if (s.positions_size() != 0) refuse("positions");
  if (s.timestamps_s_size() != 0) refuse("timestamps_s");
}

Trial read_file(const v1::CaptureFile& file, const std::string& field, const std::string& source) {
  const std::string& content = file.content();
  if (content.empty()) throw invalid_argument(field + ".file.content: empty");
  try {
    if (file.format() == "c3d") return read_c3d_with_warnings(content, source).trial;
    if (file.format() == "vicon-csv") {
      std::istringstream in(content);
      return read_vicon_csv(in, source);
    }
  } catch (const MocapFormatError& e) {
    throw invalid_argument(field + ".file.content: not a readable " + file.format() +
                           " file: " + client_text(e.what(), 512));
  }
  throw invalid_argument(field + ".file.format: unknown format '" + client_text(file.format()) + "' (c3d, vicon-csv)");
}

// The limits a trial from the wire is held to: frames, rate and coordinates.
void check_limits(const Trial& t, const std::string& field, const Limits& limits) {
  if (t.frames > static_cast<int64_t>(limits.max_frames)) {
    throw invalid_argument(field + ".file: " + std::to_string(t.frames) + " frames exceed the limit of " +
                           std::to_string(limits.max_frames));
  }
  if (!(t.frame_rate_hz > 0) || t.frame_rate_hz > limits.max_frame_rate_hz) {
    throw invalid_argument(field + ".file: a frame rate of " + number_text(t.frame_rate_hz) + " Hz is outside (0, " +
                           number_text(limits.max_frame_rate_hz) + "] Hz, the limit");
  }
  for (std::size_t i = 0; i < t.positions.size(); ++i) {
    const double v = t.positions[i];
    if (std::isfinite(v) && std::abs(v) > limits.max_abs_position_m) {
      throw invalid_argument(field + ".file: coordinate " + std::to_string(i) + " is " + number_text(v) +
                             " m, beyond the limit of +-" + number_text(limits.max_abs_position_m) + " m");
    }
  }
}

}  // namespace

Trial trial_from_capture_file(const v1::Sequence& s, const std::string& field, const Limits& limits) {
  check_no_inline_fields(s, field);
  const std::string id = s.id().empty() ? field : client_text(s.id());
  Trial t = read_file(s.file(), field, id);
  check_limits(t, field, limits);
  if (!t.timestamps_s.empty()) {
    // A timed file (a tracker's frame times) is resampled to its nominal rate, as timestamps_s is.
    IrregularSamplingOptions sampling;
    sampling.max_frames = static_cast<int64_t>(limits.max_frames);
    try {
      t = resample_to_nominal_rate(t, t.timestamps_s, sampling);
    } catch (const std::invalid_argument& e) {
      throw invalid_argument(field + ".file.content: " + client_text(e.what(), 512));
    }
  }
  t.id = id;
  return t;
}

}  // namespace motion::server
