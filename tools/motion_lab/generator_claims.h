// `motion-lab eval generator --strategy-model PATH`: the study's conditional
// claims (core/generate/conditional_claims.h) on motions generated per cell
// and the real comparison motions, as JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/generate/generator_metrics.h"
#include "core/generate/generator_model.h"

namespace motion::lab {

// count / cells motions per cell (seed and truncation of `options`); the
// strategy classifier is a checkpoint or a model folder (the version it serves by default).
nlohmann::json conditional_claims_json(const GeneratorModel& model, const SynthesisSplit& split,
                                       const std::string& strategy_model, const GeneratorEvaluationOptions& options);

}  // namespace motion::lab
