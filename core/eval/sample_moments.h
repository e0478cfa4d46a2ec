// The mean and the variance of a sample: the one definition the generator's
// figures share.
#pragma once

#include <vector>

namespace motion {

// The arithmetic mean; NaN when empty.
double sample_mean(const std::vector<double>& values);

// The unbiased variance, sum (x - mean)^2 / (n - 1); NaN for fewer than two values.
double sample_variance(const std::vector<double>& values);

}  // namespace motion
