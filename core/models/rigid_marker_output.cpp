#include "core/models/rigid_marker_output.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/naming/markers.h"
#include "core/ops/activation.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"

namespace motion {

namespace {

constexpr int kGroupMarkers = 11;  // markers in the three groups
constexpr int kLeftShoulder = 5, kRightShoulder = 6, kLeftHand = 11, kRightHand = 12;
constexpr int kLeftToe = 13;
constexpr int kLeftHip = 7;                  // LASI; RASI follows
constexpr double kNormFloor = 1e-12;         // |a| = sqrt(|a|^2 + floor)
constexpr double kParameterStdFloor = 1e-3;  // metres for centroids, unit-vector components for directions

Eigen::Vector3d marker_of(const float* frame, int m) { return {frame[3 * m], frame[3 * m + 1], frame[3 * m + 2]}; }

Eigen::Vector3d mean_of(const float* frame, const std::vector<int>& markers) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int m : markers) sum += marker_of(frame, m);
  return sum / static_cast<double>(markers.size());
}

struct GroupFrame {
  Eigen::Vector3d centroid;
  Eigen::Matrix3d rotation;  // columns e1 e2 e3
};

GroupFrame group_frame(const float* frame, const RigidMarkerGroup& group) {
  GroupFrame f;
  f.centroid = mean_of(frame, group.markers);
  const Eigen::Vector3d right = mean_of(frame, group.right) - mean_of(frame, group.left);
  const Eigen::Vector3d forward = mean_of(frame, group.front) - mean_of(frame, group.back);
  const Eigen::Vector3d e1 = right / std::sqrt(right.squaredNorm() + kNormFloor);
  const Eigen::Vector3d f_orth = forward - forward.dot(e1) * e1;
  const Eigen::Vector3d e2 = f_orth / std::sqrt(f_orth.squaredNorm() + kNormFloor);
  f.rotation.col(0) = e1;
  f.rotation.col(1) = e2;
  f.rotation.col(2) = e1.cross(e2);
  return f;
}

// Tensor of shape `shape` from doubles.
template <typename T>
void assign(Tensor<T>& destination, const std::vector<double>& values) {
  if (destination.numel() != static_cast<int64_t>(values.size())) {
    throw std::logic_error("RigidMarkerOutput: buffer size mismatch");
  }
  for (std::size_t i = 0; i < values.size(); ++i) destination.data()[i] = static_cast<T>(values[i]);
}

// |v| over the last dimension of (B, T, 3), kept: sqrt(|v|^2 + kNormFloor).
template <typename T>
Tensor<T> norm_of(const Tensor<T>& v) {
  return sqrt(add_scalar(sum_dims(square(v), {2}, true), static_cast<T>(kNormFloor)));
}

template <typename T>
Tensor<T> unit(const Tensor<T>& v) {
  return div(v, norm_of(v));
}

template <typename T>
Tensor<T> component(const Tensor<T>& v, int64_t k) {
  return slice(v, 2, k, 1);
}

// e1 x e2, componentwise on (B, T, 3).
template <typename T>
Tensor<T> cross(const Tensor<T>& a, const Tensor<T>& b) {
  const Tensor<T> ax = component(a, 0), ay = component(a, 1), az = component(a, 2);
  const Tensor<T> bx = component(b, 0), by = component(b, 1), bz = component(b, 2);
  return concat<T>({sub(mul(ay, bz), mul(az, by)), sub(mul(az, bx), mul(ax, bz)), sub(mul(ax, by), mul(ay, bx))}, 2);
}

}  // namespace

const std::vector<RigidMarkerGroup>& rigid_marker_groups() {
  static const std::vector<RigidMarkerGroup> groups = {
      {"head", {0, 1, 2, 3}, {0, 2}, {1, 3}, {0, 1}, {2, 3}},
      {"thorax", {4, 5, 6}, {5}, {6}, {5, 6}, {4}},
      {"pelvis", {7, 8, 9, 10}, {7, 9}, {8, 10}, {7, 8}, {9, 10}},
  };
  return groups;
}

const std::vector<int>& free_markers() {
  static const std::vector<int> markers = {11, 12, 13, 14, 15};
  return markers;
}

std::array<double, kRigidOutputParameters> rigid_parameters_of_frame(const float* frame_48) {
  std::array<double, kRigidOutputParameters> p{};
  std::size_t k = 0;
  for (const RigidMarkerGroup& group : rigid_marker_groups()) {
    const GroupFrame f = group_frame(frame_48, group);
    for (int a = 0; a < 3; ++a) p[k++] = f.centroid[a];
    for (int a = 0; a < 3; ++a) p[k++] = f.rotation(a, 0);
    for (int a = 0; a < 3; ++a) p[k++] = f.rotation(a, 1);
  }
  for (int m : free_markers()) {
    for (int a = 0; a < 3; ++a) p[k++] = frame_48[3 * m + a];
  }
  return p;
}

namespace {

// softplus(x) = relu(x) + log(1 + exp(-|x|)) (no overflow).
template <typename T>
Tensor<T> softplus(const Tensor<T>& x) {
  const Tensor<T> magnitude = add(relu(x), relu(neg(x)));
  return add(relu(x), log(add_scalar(exp(neg(magnitude)), T(1))));
}

// h + s softplus((z - h) / s): z well above h unchanged, never below h.
template <typename T>
Tensor<T> above_floor(const Tensor<T>& z, T floor) {
  const auto s = static_cast<T>(kToeFloorSoftness);
  return add_scalar(mul_scalar(softplus(mul_scalar(add_scalar(z, -floor), T(1) / s)), s), floor);
}

// shoulder + v d'/d with v = hand - shoulder, d = |v| and
// d' = L - s softplus((L - d) / s): the hand no farther than L from the shoulder.
template <typename T>
Tensor<T> within_reach(const Tensor<T>& hand, const Tensor<T>& shoulder, T reach) {
  const auto s = static_cast<T>(kReachSoftness);
  const Tensor<T> v = sub(hand, shoulder);
  const Tensor<T> d = norm_of(v);
  const Tensor<T> slack = mul_scalar(add_scalar(neg(d), reach), T(1) / s);
  const Tensor<T> limited = add_scalar(mul_scalar(softplus(slack), -s), reach);
  return add(shoulder, mul(v, div(limited, d)));
}

// The value of rank quantile x (values.size() - 1) of `values` (no interpolation).
double rank_quantile(std::vector<float> values, double quantile) {
  const auto at = static_cast<std::ptrdiff_t>(quantile * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + at, values.end());
  return values[static_cast<std::size_t>(at)];
}

}  // namespace

template <typename T>
RigidMarkerOutput<T>::RigidMarkerOutput(bool grounded_toes, bool hands_within_reach, bool legs_within_reach) {
  if (grounded_toes) toe_floor = this->register_buffer("toe_floor", Tensor<T>::zeros({2}));
  if (hands_within_reach) reach_limit = this->register_buffer("reach_limit", Tensor<T>::zeros({2}));
  if (legs_within_reach) leg_limit = this->register_buffer("leg_limit", Tensor<T>::zeros({2}));
  marker_template = this->register_buffer("template", Tensor<T>::zeros({kGroupMarkers, 3}));
  parameter_mean = this->register_buffer("parameter_mean", Tensor<T>::zeros({kRigidOutputParameters}));
  parameter_std = this->register_buffer("parameter_std", Tensor<T>::ones({kRigidOutputParameters}));
  output_mean = this->register_buffer("output_mean", Tensor<T>::zeros({kFeatureCount}));
  output_std = this->register_buffer("output_std", Tensor<T>::ones({kFeatureCount}));
}

template <typename T>
void RigidMarkerOutput<T>::fit(const Tensor<float>& x_normalised, const FeatureNormalization& normalization) {
  if (x_normalised.dim() != 3 || x_normalised.size(2) != kFeatureCount || x_normalised.numel() == 0) {
    throw std::invalid_argument("RigidMarkerOutput::fit: motions must be (N, T, 48), N, T >= 1");
  }
  if (normalization.features() != kFeatureCount) {
    throw std::invalid_argument("RigidMarkerOutput::fit: the normalisation must have 48 features");
  }
  const int64_t frames = x_normalised.numel() / kFeatureCount;
  std::vector<float> metres(x_normalised.data(), x_normalised.data() + x_normalised.numel());
  normalization.invert(metres.data(), frames);
  Eigen::MatrixXd offsets = Eigen::MatrixXd::Zero(kGroupMarkers, 3);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(kRigidOutputParameters);
  Eigen::VectorXd sum_sq = Eigen::VectorXd::Zero(kRigidOutputParameters);
  for (int64_t r = 0; r < frames; ++r) {
    const float* frame = metres.data() + r * kFeatureCount;
    int row = 0;
    for (const RigidMarkerGroup& group : rigid_marker_groups()) {
      const GroupFrame f = group_frame(frame, group);
      for (int m : group.markers) {
        offsets.row(row++) += (f.rotation.transpose() * (marker_of(frame, m) - f.centroid)).transpose();
      }
    }
    const auto p = rigid_parameters_of_frame(frame);
    const Eigen::Map<const Eigen::VectorXd> v(p.data(), kRigidOutputParameters);
    sum += v;
    sum_sq += v.cwiseProduct(v);
  }
  const auto n = static_cast<double>(frames);
  offsets /= n;
  std::vector<double> t(offsets.size()), mean(kRigidOutputParameters), std(kRigidOutputParameters);
  for (int m = 0; m < kGroupMarkers; ++m) {
    for (int a = 0; a < 3; ++a) t[static_cast<std::size_t>(3 * m + a)] = offsets(m, a);
  }
  for (int k = 0; k < kRigidOutputParameters; ++k) {
    mean[static_cast<std::size_t>(k)] = sum[k] / n;
    const double variance = std::max(0.0, sum_sq[k] / n - (sum[k] / n) * (sum[k] / n));
    std[static_cast<std::size_t>(k)] = std::max(std::sqrt(variance), kParameterStdFloor);
  }
  assign(marker_template, t);
  assign(parameter_mean, mean);
  assign(parameter_std, std);
  assign(output_mean, normalization.mean());
  assign(output_std, normalization.stddev());
  fit_limits(metres, frames);
}

template <typename T>
void RigidMarkerOutput<T>::fit_limits(const std::vector<float>& metres, int64_t frames) {
  // Quantiles, not the extremes: a single glitched sample must not move a limit.
  std::vector<float> values(static_cast<std::size_t>(frames));
  const auto at = [&](int64_t r, int marker, int axis) {
    return metres[static_cast<std::size_t>(r * kFeatureCount + 3 * marker + axis)];
  };
  if (grounded_toes()) {
    double floors[2];
    for (int k = 0; k < 2; ++k) {
      for (int64_t r = 0; r < frames; ++r) values[static_cast<std::size_t>(r)] = at(r, kLeftToe + k, 2);
      floors[k] = rank_quantile(values, kToeFloorQuantile);
    }
    assign(toe_floor, {floors[0], floors[1]});
  }
  // The kReachQuantile distance of each end marker from its joint marker.
  const auto reaches = [&](const int(&ends)[2], const int(&joints)[2], Tensor<T>& limit) {
    double reach[2];
    for (int k = 0; k < 2; ++k) {
      for (int64_t r = 0; r < frames; ++r) {
        double sq = 0;
        for (int a = 0; a < 3; ++a) sq += std::pow(at(r, ends[k], a) - at(r, joints[k], a), 2);
        values[static_cast<std::size_t>(r)] = static_cast<float>(std::sqrt(sq));
      }
      reach[k] = rank_quantile(values, kReachQuantile);
    }
    assign(limit, {reach[0], reach[1]});
  };
  if (hands_within_reach()) reaches({kLeftHand, kRightHand}, {kLeftShoulder, kRightShoulder}, reach_limit);
  if (legs_within_reach()) reaches({kLeftToe, kLeftToe + 1}, {kLeftHip, kLeftHip + 1}, leg_limit);
}

template <typename T>
Tensor<T> RigidMarkerOutput<T>::forward(const Tensor<T>& params) const {
  if (params.dim() != 3 || params.size(2) != kRigidOutputParameters) {
    throw std::invalid_argument("RigidMarkerOutput: parameters must be (B, T, 42), got " +
                                shape_to_string(params.shape()));
  }
  const Tensor<T> u = add(mul(params, parameter_std), parameter_mean);
  std::vector<Tensor<T>> markers(kMarkerCount);
  int64_t offset = 0;
  int row = 0;
  for (const RigidMarkerGroup& group : rigid_marker_groups()) {
    const Tensor<T> centroid = slice(u, 2, offset, 3);
    const Tensor<T> e1 = unit(slice(u, 2, offset + 3, 3));
    const Tensor<T> forward_direction = slice(u, 2, offset + 6, 3);
    const Tensor<T> e2 = unit(sub(forward_direction, mul(sum_dims(mul(e1, forward_direction), {2}, true), e1)));
    const Tensor<T> e3 = cross(e1, e2);
    for (int m : group.markers) {
      const T* t = marker_template.data() + 3 * row++;
      markers[static_cast<std::size_t>(m)] =
          add(add(add(centroid, mul_scalar(e1, t[0])), mul_scalar(e2, t[1])), mul_scalar(e3, t[2]));
    }
    offset += kRigidGroupParameters;
  }
  for (int m : free_markers()) {
    Tensor<T> p = slice(u, 2, offset, 3);
    if (grounded_toes() && (m == kLeftToe || m == kLeftToe + 1)) {
      p = concat<T>({slice(p, 2, 0, 2), above_floor(slice(p, 2, 2, 1), toe_floor.data()[m - kLeftToe])}, 2);
    }
    markers[static_cast<std::size_t>(m)] = p;
    offset += 3;
  }
  // Each left/right end marker within its limit of the joint marker on its side.
  const auto limit_reach = [&markers](int first_end, int first_joint, const Tensor<T>& limit) {
    for (int k = 0; k < 2; ++k) {
      auto& end = markers[static_cast<std::size_t>(first_end + k)];
      end = within_reach(end, markers[static_cast<std::size_t>(first_joint + k)], limit.data()[k]);
    }
  };
  if (hands_within_reach()) limit_reach(kLeftHand, kLeftShoulder, reach_limit);
  if (legs_within_reach()) limit_reach(kLeftToe, kLeftHip, leg_limit);
  return div(sub(concat<T>(markers, 2), output_mean), output_std);
}

template <typename T>
Tensor<T> RigidMarkerOutput<T>::encode(const Tensor<T>& x_normalised) const {
  if (x_normalised.dim() != 3 || x_normalised.size(2) != kFeatureCount) {
    throw std::invalid_argument("RigidMarkerOutput::encode: motions must be (B, T, 48)");
  }
  const int64_t frames = x_normalised.numel() / kFeatureCount;
  Tensor<T> out = Tensor<T>::empty({x_normalised.size(0), x_normalised.size(1), kRigidOutputParameters});
  std::vector<float> frame(kFeatureCount);
  for (int64_t r = 0; r < frames; ++r) {
    for (int c = 0; c < kFeatureCount; ++c) {
      frame[static_cast<std::size_t>(c)] =
          static_cast<float>(x_normalised.data()[r * kFeatureCount + c] * output_std.data()[c] + output_mean.data()[c]);
    }
    const auto p = rigid_parameters_of_frame(frame.data());
    for (int k = 0; k < kRigidOutputParameters; ++k) {
      out.data()[r * kRigidOutputParameters + k] =
          static_cast<T>((p[static_cast<std::size_t>(k)] - parameter_mean.data()[k]) / parameter_std.data()[k]);
    }
  }
  return out;
}

template class RigidMarkerOutput<float>;
template class RigidMarkerOutput<double>;

}  // namespace motion
