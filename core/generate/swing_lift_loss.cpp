#include "core/generate/swing_lift_loss.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/generate/toe_values.h"
#include "core/mocap/naming/markers.h"
#include "core/ops/activation.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"

namespace motion {

namespace {

// The flat indices of toe `m`'s moving steps' higher ends and of their
// motions' lowest frames (same order), from the values.
struct MovingSteps {
  std::vector<int64_t> higher_end, lowest;
};

template <typename T>
MovingSteps moving_steps(const Tensor<T>& motions, const FeatureNormalization& normalization, int m) {
  const int64_t frames = motions.size(1);
  const auto flat = [&](int64_t b, int64_t t) { return (b * frames + t) * kFeatureCount + 3 * m + 2; };
  MovingSteps steps;
  for (int64_t b = 0; b < motions.size(0); ++b) {
    const int64_t lowest = lowest_frame(motions, normalization, b, m);
    for (int64_t t = 0; t + 1 < frames; ++t) {
      if (horizontal_step_cm(motions, normalization, b, t, m) < kSwingStepCm) continue;
      const bool later_higher =
          marker_metres(motions, normalization, b, t + 1, m, 2) > marker_metres(motions, normalization, b, t, m, 2);
      steps.higher_end.push_back(flat(b, later_higher ? t + 1 : t));
      steps.lowest.push_back(flat(b, lowest));
    }
  }
  return steps;
}

}  // namespace

template <typename T>
Tensor<T> swing_lift_loss(const Tensor<T>& motions, const FeatureNormalization& normalization) {
  if (motions.dim() != 3 || motions.size(2) != kFeatureCount || motions.size(1) < 2) {
    throw std::invalid_argument("swing_lift_loss: motions must be (B, T >= 2, 48)");
  }
  if (normalization.features() != kFeatureCount) {
    throw std::invalid_argument("swing_lift_loss: the normalisation must have 48 features");
  }
  Tensor<T> total;
  double moving = 0;
  for (int m : kToeMarkers) {
    MovingSteps steps = moving_steps(motions, normalization, m);
    const auto count = static_cast<int64_t>(steps.higher_end.size());
    if (count == 0) continue;
    moving += static_cast<double>(count);
    const Tensor<T> above =
        sub(gather(motions, std::make_shared<const std::vector<int64_t>>(std::move(steps.higher_end)), {count}),
            gather(motions, std::make_shared<const std::vector<int64_t>>(std::move(steps.lowest)), {count}));
    const auto per_unit = static_cast<T>(normalization.stddev()[static_cast<std::size_t>(3 * m + 2)] * kMetresToCm);
    const Tensor<T> shortfall = relu(add_scalar(mul_scalar(above, -per_unit), static_cast<T>(kSwingLiftCm)));
    const Tensor<T> term = sum(square(shortfall));
    total = total.defined() ? add(total, term) : term;
  }
  if (!total.defined()) return mul_scalar(sum(motions), T(0));  // no moving step: zero, in the graph
  return mul_scalar(total, static_cast<T>(1.0 / std::max(1.0, moving)));
}

template TensorF swing_lift_loss(const TensorF&, const FeatureNormalization&);
template TensorD swing_lift_loss(const TensorD&, const FeatureNormalization&);

}  // namespace motion
