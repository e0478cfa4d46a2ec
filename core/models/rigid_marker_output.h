// An output layer that keeps the body's rigid marker groups rigid by
// construction (the kinematic route,
// reduced to the groups whose markers sit on one bone).
//
// Groups (spec/markers.md indices):
//   head   LFHD RFHD LBHD RBHD (0-3)   right = mean(R) - mean(L), forward = mean(F) - mean(B)
//   thorax C7 LSHO RSHO (4-6)          right = RSHO - LSHO, forward = mean(LSHO, RSHO) - C7
//   pelvis LASI RASI LPSI RPSI (7-10)  right = mean(R) - mean(L), forward = mean(ASI) - mean(PSI)
// Each group's frame: e1 = right / |right|, e2 = the forward direction made
// orthogonal to e1 (Gram-Schmidt), e3 = e1 x e2. A group marker is
//   p_m = centroid + R t_m,   R = [e1 e2 e3],
// with t_m the marker's offset in the group frame: a template fitted once on
// the training motions (the mean of R^T (p_m - centroid) over every frame), so
// the distances inside a group are the template's in every frame.
//
// Parameters per frame (the network's 42 channels, each z-scored with the
// statistics of the same quantity in the training motions):
//   per group (head, thorax, pelvis): centroid (3), e1 direction (3),
//     forward direction (3) - the "6-D" rotation of Zhou et al. 2019 ("On the
//     continuity of rotation representations in neural networks");
//   free markers LHND RHND LTOE RTOE BOWL: their 3 coordinates (15), passed
//     through unchanged (they are already the normalised output columns).
// Grounded toes (optional, `grounded_toes`): the toe markers' heights are
// kept above a floor by construction,
//   z = h + s softplus((z_raw - h) / s),   s = kToeFloorSoftness,
// with h the toe's kToeFloorQuantile height over the training motions' frames
// (buffer toe_floor, per toe, fitted; a quantile so that glitched samples do
// not lower it): about z_raw above h + 3 s, never below h.
// Hands within reach (optional, `hands_within_reach`): each hand's distance
// from its shoulder marker (the thorax group's LSHO, RSHO) is kept below a
// reach by construction,
//   v = hand - shoulder, d = |v|, d' = L - s softplus((L - d) / s),
//   hand' = shoulder + v d' / d,                   s = kReachSoftness,
// with L the hand's kReachQuantile distance over the training motions' frames
// (buffer reach_limit, per hand, fitted): hand' = hand for d below about
// L - 3 s, never farther than L, the direction from the shoulder unchanged.
// Legs within reach (optional, `legs_within_reach`): each toe the same way
// within its leg's reach of the hip marker on its side (LTOE of LASI, RTOE of
// RASI; buffer leg_limit, kReachQuantile of the training frames' distances),
// after the floor: a body cannot travel and leave its feet behind.
// Output: (B, T, 48) canonical columns, normalised with the model's 48-column
// statistics (core/mocap/preprocessing/normalization.h), as the reference generator's.
//
// Jacobian: every step is a composition of differentiable engine ops (slice,
// broadcast add/mul/div, sqrt, sum_dims, concat), so the backward is theirs:
//   normalise  v = (u - s_mean) / s_std            dv/du = 1 / s_std
//   Gram-Schmidt e1 = a / |a|, b' = b - (e1.b) e1, e2 = b' / |b'|, e3 = e1 x e2
//   markers    p_m = c + e1 t_m1 + e2 t_m2 + e3 t_m3   (t_m constant)
//   floor      dz/dz_raw = sigmoid((z_raw - h) / s)
//   reach      d'(d) = L - s softplus((L - d) / s), dd'/dd = sigmoid((L - d) / s);
//              hand' = shoulder + v d'/d, so the hand's and the shoulder's
//              gradients follow by the product and quotient rules
// |a| is computed as sqrt(|a|^2 + kNormFloor) so a vanishing direction gives
// a finite gradient.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/mocap/preprocessing/normalization.h"
#include "core/nn/module.h"

namespace motion {

struct RigidMarkerGroup {
  const char* name;
  std::vector<int> markers;                   // canonical indices
  std::vector<int> left, right, front, back;  // markers averaged for the right and forward axes
};
// The three groups above, in parameter order.
const std::vector<RigidMarkerGroup>& rigid_marker_groups();
// The markers outside every group, in parameter order (LHND RHND LTOE RTOE BOWL).
const std::vector<int>& free_markers();

inline constexpr int64_t kRigidGroupParameters = 9;    // centroid, e1 direction, forward direction
inline constexpr int64_t kRigidOutputParameters = 42;  // 3 groups x 9 + 5 free markers x 3
inline constexpr double kToeFloorSoftness = 0.005;     // metres
inline constexpr double kToeFloorQuantile = 0.001;
inline constexpr double kReachSoftness = 0.01;  // metres
inline constexpr double kReachQuantile = 0.999;

// The group quantities of one frame of canonical markers in metres:
// centroid, e1 direction (right, unnormalised) and forward direction of each
// group, then the free markers' coordinates (42 values, parameter order).
std::array<double, kRigidOutputParameters> rigid_parameters_of_frame(const float* frame_48);

template <typename T>
class RigidMarkerOutput : public Module<T> {
 public:
  // Identity statistics and an empty template; fit() or a checkpoint fills them.
  explicit RigidMarkerOutput(bool grounded_toes = false, bool hands_within_reach = false,
                             bool legs_within_reach = false);
  bool grounded_toes() const { return toe_floor.defined(); }
  bool hands_within_reach() const { return reach_limit.defined(); }
  bool legs_within_reach() const { return leg_limit.defined(); }
  // Fits the template and the parameter statistics on normalised motions x
  // (N, T, 48) with their normalisation (the model's), and stores that
  // normalisation for the output.
  void fit(const Tensor<float>& x_normalised, const FeatureNormalization& normalization);
  // params (B, T, 42), z-scored as above -> (B, T, 48) normalised markers.
  Tensor<T> forward(const Tensor<T>& params) const;
  // The z-scored parameters of normalised motions (B, T, 48) (no graph):
  // forward(encode(x)) reproduces x's free markers exactly and its group
  // markers as the best rigid copy of the template under this frame choice.
  Tensor<T> encode(const Tensor<T>& x_normalised) const;

  // Buffers (saved in checkpoints as <prefix>.template etc.):
  Tensor<T> marker_template;                // (11, 3): t_m of the group markers, group order
  Tensor<T> parameter_mean, parameter_std;  // (42)
  Tensor<T> output_mean, output_std;        // (48)
  Tensor<T> toe_floor;                      // (2): LTOE, RTOE lowest heights; undefined unless grounded
  Tensor<T> reach_limit;                    // (2): LHND, RHND farthest from their shoulders; undefined unless limited
  Tensor<T> leg_limit;                      // (2): LTOE, RTOE farthest from their hips; undefined unless limited

 private:
  // The toe floor and the reach limits (those this layer has) from the
  // training frames in metres (frames x 48).
  void fit_limits(const std::vector<float>& metres, int64_t frames);
};

extern template class RigidMarkerOutput<float>;
extern template class RigidMarkerOutput<double>;

}  // namespace motion
