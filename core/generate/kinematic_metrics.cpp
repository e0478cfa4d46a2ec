#include "core/generate/kinematic_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "core/eval/quantile.h"
#include "core/eval/sample_moments.h"
#include "core/generate/conditional_claims.h"
#include "core/generate/generator_metrics.h"
#include "core/generate/scene_accuracy.h"

namespace motion {
namespace {

constexpr int kLhnd = 11, kRhnd = 12, kLtoe = 13, kRtoe = 14, kBowl = 15;
constexpr int kWaist[] = {7, 8, 9, 10};
constexpr int kHead[] = {0, 1, 2, 3};
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector3d marker(const FeatureMatrix& m, int64_t t, int k) {
  return {m(t, 3 * k), m(t, 3 * k + 1), m(t, 3 * k + 2)};
}

template <std::size_t N>
Eigen::Vector3d centre(const FeatureMatrix& m, int64_t t, const int (&markers)[N]) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k : markers) sum += marker(m, t, k);
  return sum / static_cast<double>(N);
}

// Mean and largest speed of a point track over the frame steps.
template <typename Point>
void speeds(const FeatureMatrix& m, double step_s, Point point, Eigen::VectorXd& out, int& i) {
  double sum = 0, top = 0;
  for (int64_t t = 1; t < m.rows(); ++t) {
    const double v = (point(t) - point(t - 1)).norm() / step_s;
    sum += v;
    top = std::max(top, v);
  }
  out[i++] = sum / static_cast<double>(m.rows() - 1);
  out[i++] = top;
}

// Rows: the features of each motion, z-scored with `mean` and `sd`.
Eigen::MatrixXd scored_rows(const std::vector<TimedMotion>& motions, std::size_t count, const Eigen::VectorXd& mean,
                            const Eigen::VectorXd& sd) {
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(count), kKinematicFeatures);
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::VectorXd f = kinematic_features(motions[i].features, motions[i].duration_s);
    rows.row(static_cast<Eigen::Index>(i)) = ((f - mean).array() / sd.array()).matrix().transpose();
  }
  return rows;
}

double fid_or_nan(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() < 2 || b.rows() < 2 ? kNaN : frechet_distance(a, b);
}

double tempo_mps(const TimedMotion& m) {
  double path = 0;
  for (int64_t t = 1; t < m.features.rows(); ++t) {
    path += std::hypot(m.features(t, 3 * kBowl) - m.features(t - 1, 3 * kBowl),
                       m.features(t, 3 * kBowl + 1) - m.features(t - 1, 3 * kBowl + 1));
  }
  return path / m.duration_s;
}

// The last label's mean minus the first's, and its standard error, of one figure per motion.
std::pair<double, double> label_effect(const std::map<std::string, std::vector<double>>& values,
                                       const std::vector<std::string>& weights) {
  const auto first = weights.empty() ? values.end() : values.find(weights.front());
  const auto last = weights.empty() ? values.end() : values.find(weights.back());
  if (first == values.end() || last == values.end()) return {kNaN, kNaN};
  const std::vector<double>&a = first->second, &b = last->second;
  const double variance =
      sample_variance(a) / static_cast<double>(a.size()) + sample_variance(b) / static_cast<double>(b.size());
  return {sample_mean(b) - sample_mean(a), std::sqrt(variance)};
}

}  // namespace

const std::array<const char*, kKinematicFeatures>& kinematic_feature_names() {
  static const std::array<const char*, kKinematicFeatures> names{
      "LHND mean speed",   "LHND top speed",   "RHND mean speed", "RHND top speed", "BOWL mean speed", "BOWL top speed",
      "pelvis mean speed", "pelvis top speed", "head mean speed", "head top speed", "LHND height",     "RHND height",
      "BOWL height",       "head height",      "BOWL lowest",     "BOWL highest",   "hand to hand",    "LHND to BOWL",
      "RHND to BOWL",      "BOWL from pelvis", "trunk flexion",   "duration",       "LTOE mean speed", "LTOE top speed",
      "RTOE mean speed",   "RTOE top speed"};
  return names;
}

Eigen::VectorXd kinematic_features(const FeatureMatrix& m, double duration_s) {
  if (m.rows() < 2 || m.cols() != 48 || !(duration_s > 0)) {
    throw std::invalid_argument("kinematic_features: a motion of at least 2 frames x 48 over a positive duration");
  }
  const double step_s = duration_s / static_cast<double>(m.rows() - 1);
  const auto n = static_cast<double>(m.rows());
  Eigen::VectorXd f(kKinematicFeatures);
  int i = 0;
  for (int k : {kLhnd, kRhnd, kBowl})
    speeds(
        m, step_s, [&](int64_t t) { return marker(m, t, k); }, f, i);
  speeds(
      m, step_s, [&](int64_t t) { return centre(m, t, kWaist); }, f, i);
  speeds(
      m, step_s, [&](int64_t t) { return centre(m, t, kHead); }, f, i);
  double hands_z[2] = {0, 0}, bowl_z = 0, head_z = 0, lowest = 1e9, highest = -1e9;
  double hand_gap = 0, hand_bowl[2] = {0, 0}, bowl_pelvis = 0;
  for (int64_t t = 0; t < m.rows(); ++t) {
    const Eigen::Vector3d l = marker(m, t, kLhnd), r = marker(m, t, kRhnd), b = marker(m, t, kBowl);
    const Eigen::Vector3d pelvis = centre(m, t, kWaist);
    hands_z[0] += l.z();
    hands_z[1] += r.z();
    bowl_z += b.z();
    head_z += centre(m, t, kHead).z();
    lowest = std::min(lowest, b.z());
    highest = std::max(highest, b.z());
    hand_gap += (l - r).norm();
    hand_bowl[0] += (l - b).norm();
    hand_bowl[1] += (r - b).norm();
    bowl_pelvis += (b - pelvis).head<2>().norm();
  }
  for (double v : {hands_z[0] / n, hands_z[1] / n, bowl_z / n, head_z / n, lowest, highest, hand_gap / n,
                   hand_bowl[0] / n, hand_bowl[1] / n, bowl_pelvis / n}) {
    f[i++] = v;
  }
  f[i++] = trunk_flexion_deg(from_feature_matrix(m, 1.0 / step_s)) * std::numbers::pi / 180.0;
  f[i++] = duration_s;
  for (int k : {kLtoe, kRtoe})
    speeds(
        m, step_s, [&](int64_t t) { return marker(m, t, k); }, f, i);
  return f;
}

Stepping stepping(const std::vector<TimedMotion>& motions) {
  Stepping s{0, kNaN, kNaN};
  std::vector<double> ratios, legs;
  for (const TimedMotion& motion : motions) {
    const FeatureMatrix& m = motion.features;
    if (m.rows() < 2) continue;
    double leg = 0;
    for (int64_t t = 0; t < m.rows(); ++t) {
      const Eigen::Vector3d pelvis = centre(m, t, kWaist);
      for (int k : {kLtoe, kRtoe}) leg = std::max(leg, (marker(m, t, k) - pelvis).norm());
    }
    legs.push_back(leg);
    const int64_t last = m.rows() - 1;
    const double pelvis_travel = (centre(m, last, kWaist) - centre(m, 0, kWaist)).head<2>().norm();
    if (!(pelvis_travel > kSteppingPelvisTravel)) continue;
    double toes = 0;
    for (int k : {kLtoe, kRtoe}) toes += (marker(m, last, k) - marker(m, 0, k)).head<2>().norm() / 2;
    ratios.push_back(toes / pelvis_travel);
  }
  s.motions = static_cast<int64_t>(ratios.size());
  if (!ratios.empty()) s.toe_over_pelvis = quantile(std::move(ratios), 0.5);
  if (!legs.empty()) {  // nearest rank, not quantile()'s interpolation: the 99th-percentile motion itself
    std::sort(legs.begin(), legs.end());
    s.leg_p99_m = legs[std::min(legs.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(legs.size())))];
  }
  return s;
}

KinematicFid kinematic_fid(const std::vector<TimedMotion>& generated, const std::vector<TimedMotion>& train,
                           const std::vector<TimedMotion>& held_out, const std::vector<TimedMotion>& reference) {
  KinematicFid k{kNaN, kNaN, kNaN, {}};
  if (train.size() < 2) return k;
  Eigen::MatrixXd raw(static_cast<Eigen::Index>(train.size()), kKinematicFeatures);
  for (std::size_t i = 0; i < train.size(); ++i) {
    raw.row(static_cast<Eigen::Index>(i)) = kinematic_features(train[i].features, train[i].duration_s).transpose();
  }
  const Eigen::VectorXd mean = raw.colwise().mean().transpose();
  const Eigen::VectorXd sd =
      ((raw.rowwise() - mean.transpose()).array().square().colwise().mean().sqrt().transpose()).max(1e-9).matrix();
  const Eigen::MatrixXd train_rows = scored_rows(train, train.size(), mean, sd);
  const Eigen::MatrixXd reference_rows = scored_rows(reference, reference.size(), mean, sd);
  const Eigen::MatrixXd generated_rows = scored_rows(generated, generated.size(), mean, sd);
  k.fid_train = fid_or_nan(generated_rows, train_rows);
  if (generated_rows.rows() > 0) {
    const Eigen::VectorXd gap = generated_rows.colwise().mean().transpose();
    k.mean_gap_sd.assign(gap.data(), gap.data() + gap.size());
  }
  k.fid_matched =
      fid_or_nan(scored_rows(generated, std::min(generated.size(), reference.size()), mean, sd), reference_rows);
  k.fid_matched_floor = fid_or_nan(scored_rows(held_out, held_out.size(), mean, sd), reference_rows);
  return k;
}

WeightEffects weight_effects(const std::vector<TimedMotion>& motions, const std::vector<std::string>& weights) {
  std::map<std::string, std::vector<double>> tempo, flexion;
  for (const TimedMotion& m : motions) {
    tempo[m.weight].push_back(tempo_mps(m));
    flexion[m.weight].push_back(
        trunk_flexion_deg(from_feature_matrix(m.features, static_cast<double>(m.features.rows() - 1) / m.duration_s)));
  }
  WeightEffects e;
  for (const auto& [w, v] : tempo) e.tempo_mps[w] = sample_mean(v);
  for (const auto& [w, v] : flexion) e.flexion_deg[w] = sample_mean(v);
  std::tie(e.tempo_effect_mps, e.tempo_effect_se_mps) = label_effect(tempo, weights);
  std::tie(e.flexion_effect_deg, e.flexion_effect_se_deg) = label_effect(flexion, weights);
  return e;
}

}  // namespace motion
