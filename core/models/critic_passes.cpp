#include "core/models/critic_passes.h"

#include <functional>

#include "core/parallel/run_concurrently.h"

namespace motion {

template <typename T>
CriticPassResults<T> run_critic_passes(Critic<T>& critic, const std::vector<CriticPassInput<T>>& inputs,
                                       const PenaltyInputs<T>& penalty) {
  CriticPassResults<T> results;
  results.scores.resize(inputs.size());
  // In this order, with two threads, the scores on real and fake motions
  // share one thread and the penalty (a forward and a backward pass) has the
  // other (parallel_for deals contiguous runs of tasks).
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    tasks.push_back([&, i] { results.scores[i] = critic.forward(inputs[i].x, inputs[i].y); });
  }
  if (penalty.eps.defined()) {
    tasks.push_back(
        [&] { results.penalty = gradient_penalty(critic, penalty.real, penalty.fake, penalty.y, penalty.eps); });
  }
  if (critic.config().batch_norm) {  // running statistics: updated in this order, on the caller
    for (const auto& task : tasks) task();
    return results;
  }
  run_concurrently(tasks);
  return results;
}

template CriticPassResults<float> run_critic_passes(Critic<float>&, const std::vector<CriticPassInput<float>>&,
                                                    const PenaltyInputs<float>&);
template CriticPassResults<double> run_critic_passes(Critic<double>&, const std::vector<CriticPassInput<double>>&,
                                                     const PenaltyInputs<double>&);

}  // namespace motion
