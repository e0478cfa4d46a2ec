// The mean and the variance of a sample: the one definition the classifiers'
// and the generator's figures share (mean_and_spread among them).
#pragma once

#include <vector>

namespace motion {

// The arithmetic mean; NaN when empty.
double sample_mean(const std::vector<double>& values);

// The unbiased variance, sum (x - mean)^2 / (n - 1); NaN for fewer than two values.
double sample_variance(const std::vector<double>& values);

}  // namespace motion
