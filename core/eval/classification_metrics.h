// Accuracy, per-class recall and the confusion matrix (rows: true classes,
// columns: predicted), and mean / spread over repeated runs.
#pragma once

#include <cstdint>
#include <vector>

namespace motion {

struct ClassificationMetrics {
  int64_t n = 0;
  double accuracy = 0;
  std::vector<double> recall;                   // per true class; NaN for a class with no samples
  std::vector<std::vector<int64_t>> confusion;  // [true][predicted]
};

// Throws std::invalid_argument for mismatched lengths or labels outside [0, n_classes).
ClassificationMetrics classification_metrics(const std::vector<int64_t>& truth, const std::vector<int64_t>& predicted,
                                             int64_t n_classes);

struct MeanAndSpread {
  double mean = 0;
  double stddev = 0;  // sample standard deviation (n - 1); 0 for one value
  double min = 0, max = 0;
};
MeanAndSpread mean_and_spread(const std::vector<double>& values);

}  // namespace motion
