#include "tests/support/marker_motions.h"

#include <vector>

#include "core/mocap/naming/markers.h"

namespace motion::testing_support {

FeatureNormalization identity_normalization() {
  return FeatureNormalization(std::vector<double>(kFeatureCount, 0.0), std::vector<double>(kFeatureCount, 1.0));
}

TensorF to_float(const TensorD& x) {
  TensorF f = TensorF::zeros(x.shape());
  for (int64_t i = 0; i < x.numel(); ++i) f.data()[i] = static_cast<float>(x.data()[i]);
  return f;
}

}  // namespace motion::testing_support
