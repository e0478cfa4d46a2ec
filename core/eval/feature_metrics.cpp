#include "core/eval/feature_metrics.h"

#include <Eigen/Eigenvalues>
#include <limits>
#include <map>
#include <stdexcept>

#include "core/random/random.h"

namespace motion {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::MatrixXd sqrt_psd(const Eigen::MatrixXd& m) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (m + m.transpose()));
  const Eigen::VectorXd root = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * root.asDiagonal() * es.eigenvectors().transpose();
}

void statistics(const Eigen::MatrixXd& x, Eigen::VectorXd& mu, Eigen::MatrixXd& cov) {
  if (x.rows() < 2) throw std::invalid_argument("frechet_distance: need at least 2 samples per set");
  mu = x.colwise().mean().transpose();
  const Eigen::MatrixXd centred = x.rowwise() - mu.transpose();
  cov = centred.transpose() * centred / static_cast<double>(x.rows() - 1);
}

double distance(const Eigen::MatrixXd& f, int64_t i, int64_t j) { return (f.row(i) - f.row(j)).norm(); }

// Mean distance of `pairs` random pairs of distinct members of `rows`.
double mean_pair_distance(const Eigen::MatrixXd& f, const std::vector<int64_t>& rows, int pairs, Rng& rng) {
  if (rows.size() < 2 || pairs < 1) return kNaN;
  double sum = 0;
  for (int p = 0; p < pairs; ++p) {
    const auto i = static_cast<std::size_t>(uniform_index(rng, rows.size()));
    auto j = static_cast<std::size_t>(uniform_index(rng, rows.size() - 1));
    if (j >= i) ++j;
    sum += distance(f, rows[i], rows[j]);
  }
  return sum / pairs;
}

}  // namespace

double frechet_distance(const Eigen::VectorXd& mu1, const Eigen::MatrixXd& s1, const Eigen::VectorXd& mu2,
                        const Eigen::MatrixXd& s2) {
  if (mu1.size() != mu2.size() || s1.rows() != mu1.size() || s2.rows() != mu2.size()) {
    throw std::invalid_argument("frechet_distance: dimensions differ");
  }
  const Eigen::MatrixXd r1 = sqrt_psd(s1);
  const Eigen::MatrixXd cross = sqrt_psd(r1 * s2 * r1);
  return std::max(0.0, (mu1 - mu2).squaredNorm() + s1.trace() + s2.trace() - 2.0 * cross.trace());
}

double frechet_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.cols() != b.cols()) throw std::invalid_argument("frechet_distance: feature sizes differ");
  Eigen::VectorXd mu1, mu2;
  Eigen::MatrixXd s1, s2;
  statistics(a, mu1, s1);
  statistics(b, mu2, s2);
  return frechet_distance(mu1, s1, mu2, s2);
}

double feature_diversity(const Eigen::MatrixXd& features, int pairs, uint64_t seed) {
  std::vector<int64_t> rows(static_cast<std::size_t>(features.rows()));
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = static_cast<int64_t>(i);
  Rng rng(seed);
  return mean_pair_distance(features, rows, pairs, rng);
}

double feature_multimodality(const Eigen::MatrixXd& features, const std::vector<int64_t>& cells, int pairs,
                             uint64_t seed) {
  if (static_cast<int64_t>(cells.size()) != features.rows()) {
    throw std::invalid_argument("feature_multimodality: one cell per row");
  }
  std::map<int64_t, std::vector<int64_t>> by_cell;
  for (std::size_t i = 0; i < cells.size(); ++i) by_cell[cells[i]].push_back(static_cast<int64_t>(i));
  Rng rng(seed);
  double sum = 0;
  int used = 0;
  for (const auto& [cell, rows] : by_cell) {
    if (rows.size() < 2) continue;
    sum += mean_pair_distance(features, rows, pairs, rng);
    ++used;
  }
  return used > 0 ? sum / used : kNaN;
}

}  // namespace motion
