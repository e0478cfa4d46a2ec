#include "core/eval/classification_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/eval/sample_moments.h"

namespace motion {

ClassificationMetrics classification_metrics(const std::vector<int64_t>& truth, const std::vector<int64_t>& predicted,
                                             int64_t n_classes) {
  if (truth.size() != predicted.size()) {
    throw std::invalid_argument("classification_metrics: " + std::to_string(truth.size()) + " labels but " +
                                std::to_string(predicted.size()) + " predictions");
  }
  if (n_classes < 1) throw std::invalid_argument("classification_metrics: n_classes must be >= 1");
  ClassificationMetrics m;
  m.n = static_cast<int64_t>(truth.size());
  m.confusion.assign(static_cast<std::size_t>(n_classes), std::vector<int64_t>(static_cast<std::size_t>(n_classes), 0));
  int64_t correct = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const int64_t t = truth[i], p = predicted[i];
    if (t < 0 || t >= n_classes || p < 0 || p >= n_classes) {
      throw std::invalid_argument("classification_metrics: label outside [0, " + std::to_string(n_classes) + ")");
    }
    ++m.confusion[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)];
    if (t == p) ++correct;
  }
  m.accuracy = m.n > 0 ? static_cast<double>(correct) / static_cast<double>(m.n) : 0.0;
  for (int64_t c = 0; c < n_classes; ++c) {
    const auto& row = m.confusion[static_cast<std::size_t>(c)];
    int64_t total = 0;
    for (int64_t v : row) total += v;
    m.recall.push_back(total > 0 ? static_cast<double>(row[static_cast<std::size_t>(c)]) / static_cast<double>(total)
                                 : std::numeric_limits<double>::quiet_NaN());
  }
  return m;
}

MeanAndSpread mean_and_spread(const std::vector<double>& values) {
  MeanAndSpread s;
  if (values.empty()) return s;
  s.mean = sample_mean(values);
  s.stddev = values.size() > 1 ? std::sqrt(sample_variance(values)) : 0.0;
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

}  // namespace motion
