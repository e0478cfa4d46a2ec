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
};

}  // namespace motion::server
