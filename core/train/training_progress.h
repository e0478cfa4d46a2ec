// What long-running training reports while it runs, shared by the
// classifier and the generator trainers (and through them the CLI's progress
// bar and the server's streaming Train endpoint).
#pragma once

#include <functional>
#include <map>
#include <stop_token>
#include <string>

namespace motion {

struct TrainingProgress {
  int epoch = 0;     // 1-based, the epoch just finished
  int epochs = 0;    // planned
  int64_t step = 0;  // optimizer steps so far
  double elapsed_s = 0;
  double eta_s = 0;  // estimated seconds to the planned end
  // Named scalars of this epoch, e.g. train_loss, train_accuracy,
  // val_loss, val_accuracy (classifier) or critic_loss, wasserstein,
  // gradient_penalty, generator_loss (generator).
  std::map<std::string, double> metrics;
  bool improved = false;  // this epoch is the best so far (the kept weights)
};

using TrainingCallback = std::function<void(const TrainingProgress&)>;

// Estimated seconds left after `done` of `total` units took `elapsed_s`.
inline double estimate_remaining_s(double elapsed_s, double done, double total) {
  if (done <= 0) return 0;
  return elapsed_s / done * (total - done);
}

}  // namespace motion
