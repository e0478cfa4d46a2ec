// The served models as motionctl shows them, and the version a rollback
// returns to.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "motion/v1/motion.pb.h"

namespace motion::client {

// One line: name, kind, default version, task, state, policy, serving
// versions, labels (sorted) and the load error if any.
std::string model_line(const motion::v1::ModelInfo& model);

// Every field of the model as one JSON object (`motionctl models --json`).
nlohmann::json model_json(const motion::v1::ModelInfo& model);

// The newest version on disk older than `than` that neither failed to load
// nor is unserved (e.g. refused by the promotion gate), or 0.
int64_t previous_version(const motion::v1::ModelInfo& model, int64_t than);

}  // namespace motion::client
