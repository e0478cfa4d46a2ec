// Where a motion-lab command writes a model (--out): a .ckpt file is saved
// as is; a model folder gets the next version through the promotion gate
// (core/classify/promotion_gate.h) when the folder already serves a version:
// a refused version is stored unserved and labelled candidate unless
// --force. Generators have no reference gate: into a folder that already
// has versions they are stored as candidates unless --force (promote one by
// label or policy with motionctl). A training run stopped by Ctrl-C is not
// published unless --publish-interrupted: its checkpoint is kept as
// <folder>/interrupted.ckpt.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/classify/classifier_model.h"
#include "core/classify/promotion_gate.h"
#include "core/io/checkpoint.h"

namespace motion::lab {

inline constexpr const char* kInterruptedFileName = "interrupted.ckpt";

struct PublishTarget {
  std::string out;
  bool force = false;
  bool publish_interrupted = false;

  // --force (and, for training commands, --publish-interrupted).
  void add_options(CLI::App& cmd, bool training);
  bool is_file() const;

  // The gate's decision for a classifier going into the folder `out`.
  PromotionDecision classifier_decision(const ClassifierModel& model, std::optional<uint64_t> corpus_seed) const;
  // The decision for a generator: serve only into a folder without versions, or with --force.
  PromotionDecision generator_decision() const;

  // Writes the checkpoint (see above); returns {"model": path, "serving": ..., "gate": ...}.
  nlohmann::ordered_json write(const Checkpoint& checkpoint,
                               const std::vector<std::pair<std::string, std::string>>& extra_files,
                               const PromotionDecision& decision, bool interrupted) const;
};

}  // namespace motion::lab
