// What a GAN training run needs beyond the networks' weights to continue
// from its per-epoch checkpoint as if it had not stopped: both networks'
// Adam states (first and second moment estimates, step counts), the
// auxiliary cell classifier's weights and Adam state when the run has one,
// the loop's random stream, its sample order and its count of critic steps
// since the last generator step. A run of N + M epochs and one of N resumed for M then
// end with the same weights.
//
// In a checkpoint (core/io/checkpoint.h) beside the model's tensors:
//   tensors  optimizer.{generator,critic,auxiliary}.{m,v}.<parameter name>
//            resume.auxiliary.<parameter name>
//   metadata optimizer.{generator,critic,auxiliary}.steps
//            resume.draws (std::mt19937_64's text form),
//            resume.critic_steps_since_generator, resume.order (indices)
// A checkpoint written before the auxiliary classifier and the draws were
// kept has only the two networks' Adam states; a run resumed from it starts
// those afresh. A published model version carries none of it; the
// per-epoch `training.ckpt` of motion-lab train generator does.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/io/checkpoint.h"
#include "core/nn/module.h"
#include "core/optim/optimizer.h"
#include "core/random/random.h"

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

struct GanResumeState {
  AdamState generator, critic;
  NamedTensors<float> auxiliary_weights;  // by parameter name; empty: none kept
  AdamState auxiliary;
  std::optional<Rng> draws;  // the loop's random stream; unset: none kept
  int64_t critic_steps_since_generator = 0;
  std::vector<int64_t> order;  // the loop's sample order, which each epoch reshuffles
  bool empty() const { return generator.first_moments.empty() && critic.first_moments.empty(); }
  bool has_auxiliary() const { return !auxiliary_weights.empty(); }

  void append_to(Checkpoint& checkpoint) const;
  // The state in `checkpoint`, or an empty one when it has none. Throws
  // CheckpointError for a partial or malformed state.
  static GanResumeState from_checkpoint(const Checkpoint& checkpoint);
};

}  // namespace motion
