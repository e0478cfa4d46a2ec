// The part of a carry's duration that its motion explains beyond its
// condition cell (the duration is learned too).
//
// The generator produces 32 frames spread evenly over the carry, so the
// frames themselves carry no speed. Yet the path of the bowl says much about
// how long the carry took: a turn, a lift over an obstacle, a hand-off. This
// regression learns that from the real training trials:
//
//   log d = m[cell] + b + w . (x - xbar) + e,   e ~ N(0, s^2)
//
// with m the per-cell mean log-duration (DurationModel) and x the BOWL
// marker's 32 x 3 z-scored coordinates (the generator's own output space, so
// the same w applies to a generated motion before its normalisation is
// undone). Only the bowl: with all 16 markers the fit also read the
// participants' bodies, and a lambda that cross-validated well on the
// training participants made predictions for new people worse than the cell
// means alone (docs/results-history.md). w is ridge regression on the residuals
// r = log d - m[cell]:
//   w = (Xc^T Xc + lambda I)^-1 Xc^T (r - b),  b = mean(r)
// with Xc the centred features (one eigendecomposition of Xc^T Xc per fold
// serves every lambda of the grid). lambda is chosen by leave-one-group-out
// cross-validation (group = participant, so it is judged on people it has not
// seen) over a grid, the cell means refitted inside every fold. When no
// lambda beats the cell means alone, the term stays inactive. s is the
// out-of-fold residual standard deviation at the chosen lambda.
//
// Generated motions are not yet real enough for an absolute reading: their
// bowl paths sit off the real ones, and the raw term lengthened them on
// average. So the term is centred per cell on the generator's own motions
// (generated_offset_log, set by GeneratorModel::calibrate_duration_motion_term):
// it moves a generated duration up or down within its cell by what the
// motion looks like, and leaves the cell's mean where the real trials put it.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace motion {

inline constexpr int64_t kDurationMotionValues = 32 * 48;  // a normalised motion, frame-major
inline constexpr int64_t kDurationFeatures = 32 * 3;       // its BOWL columns

struct DurationRegressionSample {
  const float* motion = nullptr;  // kDurationMotionValues normalised values
  int64_t cell = 0;
  double duration_s = 0;
  std::string group;  // participant: the cross-validation folds
};

struct DurationRegression {
  std::vector<double> weights;       // kDurationFeatures; empty: inactive
  std::vector<double> feature_mean;  // kDurationFeatures
  double intercept_log = 0;          // b
  double lambda = std::numeric_limits<double>::infinity();
  double residual_std_log = 0;  // out-of-fold, at lambda
  // The cross-validation that chose lambda (log-duration RMSE over every
  // out-of-fold prediction), with the cell means alone beside it.
  double cv_rmse_log = 0, cv_rmse_log_cell_only = 0;
  int folds = 0;
  // Per cell, the mean offset_log over the generator's own motions (empty:
  // not calibrated, nothing subtracted).
  std::vector<double> generated_offset_log;

  bool active() const { return !weights.empty(); }
  // b + w . (x - xbar) for a normalised motion; 0 when inactive.
  double offset_log(const float* motion) const;
  // offset_log less the cell's generated_offset_log: for generated motions.
  double generated_offset(const float* motion, int64_t cell) const;
  bool operator==(const DurationRegression&) const = default;
};

// The default grid of lambda (on features of unit variance, 96 of them).
std::vector<double> default_duration_lambdas();

// Throws std::invalid_argument for fewer than two groups, a cell outside
// [0, cell_count), a non-positive duration, a null motion or a lambda <= 0.
DurationRegression fit_duration_regression(const std::vector<DurationRegressionSample>& samples, int64_t cell_count,
                                           const std::vector<double>& lambdas = default_duration_lambdas());

}  // namespace motion
