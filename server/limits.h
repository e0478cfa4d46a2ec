// Request limits of the server (flags of motiond).
#pragma once

#include <cstdint>

namespace motion::server {

struct Limits {
  uint32_t max_frames = 100000;      // per sequence
  uint32_t max_sequences = 256;      // per Classify request
  uint32_t max_count = 1024;         // motions per Generate request
  uint32_t max_markers = 64;         // marker columns per sequence
  double max_output_rate_hz = 1000;  // Generate output_frame_rate_hz
  // Generate output_frame_rate_hz other than 0 (native): below it a motion has too few frames to classify.
  double min_output_rate_hz = 10;
  // Classify frame_rate_hz (a Vicon system records at most a few kHz).
  double max_frame_rate_hz = 10000;
  // |coordinate| of Classify positions and Generate placement, metres (a lab is ~10 m).
  double max_abs_position_m = 1000;
  // A response larger than this is refused before the work (the server's --max-message-bytes).
  uint64_t max_message_bytes = 16 << 20;
  // Working memory one request may need (--max-request-memory-mib).
  uint64_t max_request_memory_bytes = uint64_t{256} << 20;
};

}  // namespace motion::server
