// libFuzzer: a ClassifyStream's chunks, as motiond takes them: the request's
// sequences are the chunks in order (the first fixes the rate, the names and
// the point set; a tracker's joints become the canonical markers), each
// checked by server/convert.h, resampled to the nominal rate by the stream
// resampler when the first chunk has timestamps_s, and pushed into the online
// carry detector. A client's bad chunk must surface as a RequestError, a bad
// time as the resampler's std::invalid_argument (the stream's
// INVALID_ARGUMENT), a carry too long for the buffer as CarryBufferFull; once
// the first chunk's names are accepted, no later chunk may make the joints'
// or markers' mapping throw, and every trial handed on keeps the readers'
// invariants. A tracker's joints go through the stream's repair (tracker_repair.h, its state carried
// from chunk to chunk, as motiond keeps it); a joint that jumps and stays is its TrackerJumpError (the
// stream's INVALID_ARGUMENT).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/mocap/naming/marker_mapping.h"
#include "core/mocap/naming/point_sets.h"
#include "core/mocap/naming/tracker_repair.h"
#include "core/mocap/preprocessing/online_carry_detector.h"
#include "core/mocap/preprocessing/stream_resampler.h"
#include "fuzz/trial_invariants.h"
#include "server/convert.h"
#include "server/request_error.h"

namespace {

using motion::fuzz::require;

struct Stream {
  motion::Trial header;
  motion::PointSet set = motion::PointSet::kMarkers;
  motion::MarkerAliases aliases;
  std::optional<motion::StreamResampler> resampler;
  std::optional<motion::OnlineCarryDetector> detector;
  std::optional<motion::TrackerRepair> repair;  // a tracker stream's
};

// The stream's header; throws RequestError or std::invalid_argument (names that map onto nothing) when refused.
Stream open(const motion::v1::ClassifyRequest& request, const motion::server::Limits& limits) {
  const motion::v1::Sequence& first = request.sequences(0);
  Stream s;
  s.header = motion::server::to_stream_header(first, "chunk[0]", limits);
  s.set = motion::parse_point_set(first.point_set());  // to_stream_header accepted it
  s.aliases = motion::MarkerAliases(request.marker_aliases().begin(), request.marker_aliases().end());
  const motion::Trial canonical = s.set == motion::PointSet::kMarkers
                                      ? motion::map_to_canonical_markers(s.header, s.aliases).trial
                                      : motion::canonical_from_joints(s.header, s.set, s.aliases);
  require(canonical.markers() == motion::kMarkerCount);
  if (s.set != motion::PointSet::kMarkers)
    s.repair.emplace(s.set, motion::tracker_point_columns(s.header, s.set, s.aliases));
  motion::OnlineCarryOptions options;
  if (s.set != motion::PointSet::kMarkers) options.window = motion::detected_bowl_window(options.window);
  options.max_buffer_frames = 4000;
  s.detector.emplace(s.header.frame_rate_hz, options);
  if (first.timestamps_s_size() != 0) {
    motion::IrregularSamplingOptions sampling;
    sampling.max_frames = static_cast<int64_t>(limits.max_frames);
    s.resampler.emplace(s.header.marker_names, s.header.frame_rate_hz, sampling);
  }
  return s;
}

// One chunk; returns false when the stream would end with an error.
bool take(Stream& s, const motion::v1::Sequence& chunk, int index, const motion::server::Limits& limits) {
  if (s.resampler.has_value() != (chunk.timestamps_s_size() != 0) ||
      (s.resampler && chunk.timestamps_s_size() != static_cast<int>(chunk.frames())))
    return false;  // the server refuses chunks whose times do not match the first chunk's
  const motion::Trial slice =
      motion::server::to_stream_chunk(chunk, "chunk[" + std::to_string(index) + "]", limits, s.header);
  motion::fuzz::check_trial(slice);
  motion::Trial nominal = slice;
  if (s.resampler) {
    try {
      nominal = s.resampler->push(slice, {chunk.timestamps_s().begin(), chunk.timestamps_s().end()});
    } catch (const std::invalid_argument&) {
      return false;
    }
    require(nominal.frames <= static_cast<int64_t>(limits.max_frames));
  }
  if (nominal.frames > 0) motion::fuzz::check_trial(nominal);
  motion::Trial canonical;
  try {
    canonical = s.set == motion::PointSet::kMarkers ? motion::map_to_canonical_markers(nominal, s.aliases).trial
                                                    : motion::canonical_from_joints(nominal, s.set, *s.repair);
  } catch (const motion::TrackerJumpError&) {
    return false;
  }
  require(canonical.frames == nominal.frames);
  for (const motion::CarryEvent& e : s.detector->push(canonical))
    if (e.frames.frames > 0) motion::fuzz::check_trial(e.frames);
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  motion::v1::ClassifyRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size)) || request.sequences_size() == 0) return 0;
  motion::server::Limits limits;
  limits.max_frames = 20000;  // keeps one execution short; the checks are the same
  std::optional<Stream> stream;
  try {
    stream.emplace(open(request, limits));
  } catch (const motion::server::RequestError&) {
    return 0;
  } catch (const std::invalid_argument&) {
    return 0;  // names that map onto nothing: the server refuses the first chunk
  }
  try {
    for (int i = 0; i < request.sequences_size() && i < 8; ++i)
      if (!take(*stream, request.sequences(i), i, limits)) return 0;
    (void)stream->detector->finish();
  } catch (const motion::server::RequestError&) {
  } catch (const motion::CarryBufferFull&) {
  }
  return 0;
}
