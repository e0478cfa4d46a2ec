// Quantiles of a sample: the one definition the simulator's movement
// statistics and the generator's evaluation share (linear interpolation
// between order statistics, R's and NumPy's default).
#pragma once

#include <vector>

namespace motion {

// The q-quantile (q clamped to [0, 1]) of `values`: with the values sorted,
// x = q (n - 1) and the value at x interpolated between its neighbours
// (v[floor x] + (x - floor x)(v[floor x + 1] - v[floor x])). NaN when empty.
double quantile(std::vector<double> values, double q);

}  // namespace motion
