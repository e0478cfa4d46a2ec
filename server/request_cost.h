// What a Classify or Generate request will cost, computed from its fields
// before any engine work: an upper bound of the serialized response and of
// the working memory. check_cost refuses a request whose cost exceeds the
// message limit (--max-message-bytes) or the per-request memory budget
// (--max-request-memory-mib) with INVALID_ARGUMENT naming the fields, the
// figure and the limit: such a request fails on every retry.
#pragma once

#include <cstdint>
#include <string>

#include <grpcpp/support/status.h>

#include "motion/v1/motion.pb.h"
#include "server/limits.h"

namespace motion::server {

struct RequestCost {
  uint64_t response_bytes = 0;  // upper bound of the serialized response
  uint64_t memory_bytes = 0;    // upper bound of the engine's working memory for it
  std::string fields;           // the request fields that set the cost, e.g. "count x output_frame_rate_hz"
  std::string how;              // how the figures follow from them, for the error message
};

// `count` motions of at most `frames_per_motion` frames on the 16 canonical markers.
RequestCost generate_cost(uint32_t count, int64_t frames_per_motion, double output_rate_hz);

// The character animations of `count` motions of at most
// `frames_per_motion` frames each at the animation's rate, in the request's
// formats (generated_animation.h); motions are animated one at a time.
RequestCost animation_cost(uint32_t count, int64_t frames_per_motion, const v1::AnimationRequest& request);

// Both costs of one request: the figures added, the fields and explanations joined.
RequestCost combined_cost(const RequestCost& a, const RequestCost& b);

// Sequences are prepared one at a time: the largest one sets the memory.
RequestCost classify_cost(const v1::ClassifyRequest& request);

// Throws RequestError INVALID_ARGUMENT when the cost exceeds limits.max_message_bytes or
// limits.max_request_memory_bytes.
void check_cost(const RequestCost& cost, const Limits& limits);

// OK, or RESOURCE_EXHAUSTED when the serialized `response` exceeds limits.max_message_bytes
// (what gRPC would answer the client after the work; the server says it itself).
grpc::Status response_size_status(const google::protobuf::Message& response, const Limits& limits);

}  // namespace motion::server
