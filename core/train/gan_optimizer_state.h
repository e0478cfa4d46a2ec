// The Adam state of a GAN training run (both networks' first and second
// moment estimates and step counts), so a run resumed from its per-epoch
// checkpoint continues its optimizers instead of restarting them. It is not
// the whole run's state: the auxiliary classifier (gan_trainer.h) and the
// run's random draws start afresh in the resumed run.
//
// In a checkpoint (core/io/checkpoint.h) beside the model's tensors:
//   tensors  optimizer.{generator,critic}.{m,v}.<parameter name>
//   metadata optimizer.{generator,critic}.steps
// A published model version carries none of it; the per-epoch
// `training.ckpt` of motion-lab train generator does.
#pragma once

#include <cstdint>
#include <string>

#include "core/io/checkpoint.h"
#include "core/nn/module.h"
#include "core/optim/optimizer.h"

namespace motion {

struct AdamState {
  int64_t steps = 0;
  NamedTensors<float> first_moments, second_moments;  // by parameter name, parameter order
};

// A copy of `adam`'s moments under the names of `module`'s parameters (the
// optimizer was built on module.parameters()).
AdamState capture_adam_state(const Adam<float>& adam, const Module<float>& module);

// Copies `state` into `adam` (built on module.parameters()), all or nothing.
// Throws CheckpointError naming the parameter whose moments are missing or
// have the wrong shape.
void restore_adam_state(const AdamState& state, const Module<float>& module, Adam<float>& adam);

struct GanOptimizerState {
  AdamState generator, critic;
  bool empty() const { return generator.first_moments.empty() && critic.first_moments.empty(); }

  void append_to(Checkpoint& checkpoint) const;
  // The state in `checkpoint`, or an empty one when it has none. Throws
  // CheckpointError for a partial or malformed state.
  static GanOptimizerState from_checkpoint(const Checkpoint& checkpoint);
};

}  // namespace motion
