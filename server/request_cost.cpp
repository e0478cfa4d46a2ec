#include "server/request_cost.h"

#include <algorithm>
#include <sstream>

#include "core/mocap/naming/markers.h"
#include "server/capture_file.h"
#include "server/request_error.h"

namespace motion::server {
namespace {

constexpr uint64_t kCoordinates = uint64_t{kMarkerCount} * 3;  // per frame
// Protobuf framing of one generated Sequence besides its packed floats: the
// tags and lengths (<= 11 bytes each), id "generated-<k>", frame_rate_hz,
// frames, and the durations_s entry; the marker names are added exactly.
constexpr uint64_t kSequenceOverhead = 96;
constexpr uint64_t kResponseOverhead = 512;  // model_name, model_version, durations_s framing

uint64_t marker_name_bytes() {
  uint64_t bytes = 0;
  for (const auto& name : kMarkerNames) bytes += 2 + name.size();
  return bytes;
}

std::string format_hz(double hz) {
  std::ostringstream s;
  s << hz;
  return s.str();
}

std::string mib(uint64_t bytes) { return std::to_string((bytes + (1 << 20) - 1) >> 20) + " MiB"; }

}  // namespace

RequestCost generate_cost(uint32_t count, int64_t frames_per_motion, double output_rate_hz) {
  const uint64_t frames = static_cast<uint64_t>(std::max<int64_t>(1, frames_per_motion));
  const uint64_t values = frames * kCoordinates;
  RequestCost c;
  c.response_bytes = kResponseOverhead + uint64_t{count} * (values * 4 + kSequenceOverhead + marker_name_bytes());
  // Per motion: the trial (doubles) and the response's floats; then gRPC's serialized copy.
  c.memory_bytes = uint64_t{count} * values * (8 + 4) + c.response_bytes;
  c.fields = "count x output_frame_rate_hz";
  c.how = "count " + std::to_string(count) + " x up to " + std::to_string(frames) + " frames" +
          (output_rate_hz > 0 ? " at " + format_hz(output_rate_hz) + " Hz" : std::string(" (native)")) +
          " x 16 markers x 3";
  return c;
}

RequestCost animation_cost(uint32_t count, int64_t frames_per_motion, const v1::AnimationRequest& request) {
  // Bytes per frame of each format, and per motion besides: SKELETON 101
  // floats (root, hips and bowl translations, 23 quaternions) and the bone
  // table; BVH 78 numbers of at most 14 characters and the hierarchy; GLB
  // the same floats and a key time, and the mesh, skin and JSON.
  constexpr uint64_t kSkeletonFrame = 101 * 4, kSkeletonFixed = 4096;
  constexpr uint64_t kBvhFrame = 78 * 14 + 1, kBvhFixed = 8192;
  constexpr uint64_t kGlbFrame = 101 * 4 + 4, kGlbFixed = 65536;
  constexpr uint64_t kWorkingFrame = 4096;  // targets, poses and transforms of the motion being animated
  const uint64_t frames = static_cast<uint64_t>(std::max<int64_t>(1, frames_per_motion));
  uint64_t per_motion = 64;  // the Animation message's framing
  std::string formats;
  for (const int f : request.formats()) {
    if (f == v1::ANIMATION_FORMAT_SKELETON) per_motion += frames * kSkeletonFrame + kSkeletonFixed;
    if (f == v1::ANIMATION_FORMAT_BVH) per_motion += frames * kBvhFrame + kBvhFixed;
    if (f == v1::ANIMATION_FORMAT_GLB) per_motion += frames * kGlbFrame + kGlbFixed;
    formats +=
        (formats.empty() ? "" : "+") + v1::AnimationFormat_Name(f).substr(std::string("ANIMATION_FORMAT_").size());
  }
  RequestCost c;
  c.response_bytes = uint64_t{count} * per_motion;
  // The response as built, one motion's working set and its files, then gRPC's serialized copy.
  c.memory_bytes = 2 * c.response_bytes + frames * kWorkingFrame + per_motion;
  c.fields = "count x animation.frame_rate_hz x animation.formats";
  c.how = "count " + std::to_string(count) + " x up to " + std::to_string(frames) + " animation frames as " + formats;
  return c;
}

RequestCost combined_cost(const RequestCost& a, const RequestCost& b) {
  return {a.response_bytes + b.response_bytes, a.memory_bytes + b.memory_bytes, a.fields + " and " + b.fields,
          a.how + "; " + b.how};
}

RequestCost classify_cost(const v1::ClassifyRequest& request) {
  RequestCost c;
  uint64_t largest = 0;
  int which = 0;
  for (int i = 0; i < request.sequences_size(); ++i) {
    const v1::Sequence& s = request.sequences(i);
    // The trial as doubles, its canonical copy and two working copies (spikes, gaps); a
    // file's decoded trial and copies are bounded by its size (capture_file.h).
    const uint64_t bytes = s.has_file()
                               ? uint64_t(s.file().content().size()) * kCaptureFileMemoryPerByte
                               : uint64_t(s.positions_size()) * 8 + uint64_t{s.frames()} * kCoordinates * 8 * 3;
    if (bytes > largest) {
      largest = bytes;
      which = i;
    }
  }
  c.memory_bytes = largest;
  // Per sequence and task: id, label, classes and probabilities, model name.
  c.response_bytes =
      kResponseOverhead + uint64_t(request.sequences_size()) * (uint64_t(std::max(1, request.tasks_size())) * 256 + 64);
  c.fields = "sequences[" + std::to_string(which) + "]" +
             (request.sequences_size() && request.sequences(which).has_file() ? ".file.content" : ".frames");
  c.how = "its largest sequence, sequences[" + std::to_string(which) + "]";
  return c;
}

void check_cost(const RequestCost& cost, const Limits& limits) {
  if (cost.response_bytes > limits.max_message_bytes) {
    throw invalid_argument(cost.fields + ": the response would be up to " + std::to_string(cost.response_bytes) +
                           " bytes (" + cost.how + "), over the message limit of " +
                           std::to_string(limits.max_message_bytes) + " bytes (--max-message-bytes)");
  }
  if (cost.memory_bytes > limits.max_request_memory_bytes) {
    throw invalid_argument(cost.fields + ": the request would need up to " + mib(cost.memory_bytes) + " (" + cost.how +
                           "), over the per-request memory budget of " + mib(limits.max_request_memory_bytes) +
                           " (--max-request-memory-mib)");
  }
}

grpc::Status response_size_status(const google::protobuf::Message& response, const Limits& limits) {
  const std::size_t bytes = response.ByteSizeLong();
  if (bytes <= limits.max_message_bytes) return grpc::Status::OK;
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      "the response of " + std::to_string(bytes) + " bytes exceeds the message limit of " +
                          std::to_string(limits.max_message_bytes) + " bytes (--max-message-bytes)");
}

}  // namespace motion::server
