#include "core/generate/duration_regression.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "core/generate/duration_model.h"
#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Rows {
  std::vector<std::size_t> index;
  std::vector<int64_t> cells;
  std::vector<double> durations;
};

template <typename Keep>
Rows rows_where(const std::vector<DurationRegressionSample>& samples, Keep keep) {
  Rows r;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!keep(samples[i])) continue;
    r.index.push_back(i);
    r.cells.push_back(samples[i].cell);
    r.durations.push_back(samples[i].duration_s);
  }
  return r;
}

// The BOWL marker's x, y, z in every frame of a normalised 32 x 48 motion.
template <typename Out>
void bowl_features(const float* motion, Out&& out) {
  const int64_t bowl = 3 * (kMarkerCount - 1);
  for (int64_t frame = 0; frame < 32; ++frame) {
    for (int64_t axis = 0; axis < 3; ++axis) out(frame * 3 + axis, motion[frame * kFeatureCount + bowl + axis]);
  }
}

MatrixXd features_of(const std::vector<DurationRegressionSample>& samples, const std::vector<std::size_t>& index) {
  MatrixXd x(static_cast<Eigen::Index>(index.size()), kDurationFeatures);
  for (std::size_t k = 0; k < index.size(); ++k) {
    bowl_features(samples[index[k]].motion,
                  [&](int64_t j, float v) { x(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = v; });
  }
  return x;
}

// r - mean(r) over the rows, and the residuals of log d from the cell means.
VectorXd cell_residuals(const Rows& rows, const DurationModel& cells) {
  VectorXd r(static_cast<Eigen::Index>(rows.index.size()));
  for (std::size_t k = 0; k < rows.index.size(); ++k) {
    r(static_cast<Eigen::Index>(k)) = std::log(rows.durations[k]) - cells.mean_log(rows.cells[k]);
  }
  return r;
}

double rmse(const VectorXd& error) { return std::sqrt(error.squaredNorm() / static_cast<double>(error.size())); }

}  // namespace

double DurationRegression::offset_log(const float* motion) const {
  if (!active()) return 0;
  double s = intercept_log;
  bowl_features(motion, [&](int64_t j, float v) {
    const auto u = static_cast<std::size_t>(j);
    s += weights[u] * (v - feature_mean[u]);
  });
  return s;
}

double DurationRegression::generated_offset(const float* motion, int64_t cell) const {
  const double raw = offset_log(motion);
  if (generated_offset_log.empty()) return raw;
  return raw - generated_offset_log.at(static_cast<std::size_t>(cell));
}

std::vector<double> default_duration_lambdas() {
  return {1e-3, 3e-3, 0.01, 0.03, 0.1, 0.3, 1, 3, 10, 30, 100, 300, 1000};
}

DurationRegression fit_duration_regression(const std::vector<DurationRegressionSample>& samples, int64_t cell_count,
                                           const std::vector<double>& lambdas) {
  std::set<std::string> groups;
  for (const auto& s : samples) {
    if (!s.motion) throw std::invalid_argument("fit_duration_regression: a sample without its motion");
    if (s.cell < 0 || s.cell >= cell_count) throw std::invalid_argument("fit_duration_regression: cell out of range");
    if (!(s.duration_s > 0) || !std::isfinite(s.duration_s)) {
      throw std::invalid_argument("fit_duration_regression: durations must be positive");
    }
    groups.insert(s.group);
  }
  if (groups.size() < 2) {
    throw std::invalid_argument("fit_duration_regression: cross-validation needs at least two groups (participants)");
  }
  for (double lambda : lambdas) {
    if (!(lambda > 0) || !std::isfinite(lambda)) throw std::invalid_argument("fit_duration_regression: lambda <= 0");
  }
  const auto n = static_cast<Eigen::Index>(samples.size());
  const auto grid = static_cast<Eigen::Index>(lambdas.size());

  // Out-of-fold errors: column l for lambdas[l], and the cell means alone.
  MatrixXd error(n, grid);
  VectorXd error_cell_only(n);
  Eigen::Index at = 0;
  for (const std::string& group : groups) {
    const Rows train = rows_where(samples, [&](const DurationRegressionSample& s) { return s.group != group; });
    const Rows test = rows_where(samples, [&](const DurationRegressionSample& s) { return s.group == group; });
    const DurationModel cells = DurationModel::fit(train.cells, train.durations, cell_count);
    const VectorXd r = cell_residuals(train, cells);
    const double r_mean = r.mean();
    const MatrixXd x = features_of(samples, train.index);
    const Eigen::RowVectorXd mu = x.colwise().mean();
    const MatrixXd xc = x.rowwise() - mu;
    // (G + lambda I)^-1 for every lambda from one eigendecomposition of G = Xc^T Xc.
    const Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(xc.transpose() * xc);
    const VectorXd vr = eigen.eigenvectors().transpose() * (xc.transpose() * (r.array() - r_mean).matrix());
    const MatrixXd xv = (features_of(samples, test.index).rowwise() - mu) * eigen.eigenvectors();
    const VectorXd truth = cell_residuals(test, cells);
    for (Eigen::Index k = 0; k < truth.size(); ++k) error_cell_only(at + k) = truth(k);
    for (Eigen::Index l = 0; l < grid; ++l) {
      const VectorXd coefficients = vr.array() / (eigen.eigenvalues().array() + lambdas[static_cast<std::size_t>(l)]);
      const VectorXd predicted = (xv * coefficients).array() + r_mean;
      error.block(at, l, truth.size(), 1) = truth - predicted;
    }
    at += truth.size();
  }

  DurationRegression fit;
  fit.folds = static_cast<int>(groups.size());
  fit.cv_rmse_log_cell_only = rmse(error_cell_only);
  fit.cv_rmse_log = fit.cv_rmse_log_cell_only;
  fit.residual_std_log = fit.cv_rmse_log_cell_only;
  Eigen::Index best = -1;
  // A gain within rounding (a fully shrunk term predicts the cell means) does not count.
  double threshold = fit.cv_rmse_log_cell_only * (1 - 1e-6);
  for (Eigen::Index l = 0; l < grid; ++l) {
    const double e = rmse(error.col(l));
    if (e < threshold) {
      threshold = e;
      fit.cv_rmse_log = e;
      best = l;
    }
  }
  if (best < 0) return fit;  // the motion adds nothing the cell means do not already say

  // Refit on every sample at the chosen lambda.
  fit.lambda = lambdas[static_cast<std::size_t>(best)];
  fit.residual_std_log = fit.cv_rmse_log;
  const Rows all = rows_where(samples, [](const DurationRegressionSample&) { return true; });
  const DurationModel cells = DurationModel::fit(all.cells, all.durations, cell_count);
  const VectorXd r = cell_residuals(all, cells);
  const MatrixXd x = features_of(samples, all.index);
  const Eigen::RowVectorXd mu = x.colwise().mean();
  const MatrixXd xc = x.rowwise() - mu;
  MatrixXd g = xc.transpose() * xc;
  g.diagonal().array() += fit.lambda;
  fit.intercept_log = r.mean();
  const VectorXd w = g.ldlt().solve(xc.transpose() * (r.array() - fit.intercept_log).matrix());
  fit.weights.assign(w.data(), w.data() + w.size());
  fit.feature_mean.assign(mu.data(), mu.data() + mu.size());
  return fit;
}

}  // namespace motion
