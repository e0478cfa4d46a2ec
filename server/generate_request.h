// Generate's request checks, one home for every transport: the fields that
// need no model (count, output_frame_rate_hz, truncation, placement, the
// labels against the study's vocabulary, the animation request), and the
// engine's GenerationRequest for the served generator (the labels against
// its schema). Every failure is RequestError INVALID_ARGUMENT naming the
// field and the limit.
#pragma once

#include "motion/v1/motion.pb.h"
#include "server/generator_backend.h"
#include "server/limits.h"

namespace motion::server {

void check_generate_request(const v1::GenerateRequest& request, const Limits& limits);

// The request for `generator` (check_generate_request first).
GenerationRequest generation_request(const v1::GenerateRequest& request, const GeneratorBackend& generator);

}  // namespace motion::server
