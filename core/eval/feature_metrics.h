// Distances between sets of motion features, as the motion-generation field
// measures generated motions (Action2Motion, Guo et al. 2020; ACTOR,
// Petrovich et al. 2021), in any feature space:
//
//   FID            Frechet distance between Gaussians fitted to two feature
//                  sets: |mu1 - mu2|^2 + tr(S1 + S2 - 2 (S1^1/2 S2 S1^1/2)^1/2)
//                  (unbiased covariances; square roots of the symmetric
//                  positive semi-definite matrices by eigen-decomposition,
//                  negative eigenvalues from rounding clamped to 0)
//   diversity      mean Euclidean feature distance over random pairs
//   multimodality  the same within each cell, averaged over the cells that
//                  have two motions or more
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace motion {

// Frechet distance between the Gaussians of two feature sets (rows = samples;
// at least 2 rows each, same columns).
double frechet_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
// Frechet distance of two Gaussians given by their statistics.
double frechet_distance(const Eigen::VectorXd& mu1, const Eigen::MatrixXd& s1, const Eigen::VectorXd& mu2,
                        const Eigen::MatrixXd& s2);
// Mean distance over `pairs` random pairs of distinct rows (NaN with < 2 rows).
double feature_diversity(const Eigen::MatrixXd& features, int pairs, uint64_t seed);
// Mean over cells (with >= 2 rows) of the mean distance of `pairs` random same-cell pairs (NaN if none).
double feature_multimodality(const Eigen::MatrixXd& features, const std::vector<int64_t>& cells, int pairs,
                             uint64_t seed);

}  // namespace motion
