// The model-loading path of motiond's registry on checkpoint bytes, for the
// checkpoint harnesses: parse_checkpoint, then the classifier or generator
// its model.kind names. Expected failures (CheckpointError) return; anything
// else escapes to libFuzzer as a finding.
#pragma once

#include <string_view>

#include "core/classify/classifier_model.h"
#include "core/generate/generator_model.h"
#include "core/io/checkpoint.h"

namespace motion::fuzz {

inline void load_model_checkpoint(std::string_view bytes) {
  try {
    const Checkpoint c = parse_checkpoint(bytes, "fuzz.ckpt");
    const auto kind = c.metadata.find("model.kind");
    if (kind == c.metadata.end()) return;
    if (kind->second == "classifier") (void)ClassifierModel::from_checkpoint(c, "fuzz.ckpt");
    if (kind->second == "generator") (void)GeneratorModel::from_checkpoint(c, "fuzz.ckpt");
  } catch (const CheckpointError&) {
  }
}

}  // namespace motion::fuzz
