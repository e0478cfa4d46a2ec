// Helpers for the tests of the generator's motion losses, which take motions
// (B, T, 48) of the 16 markers normalised with a FeatureNormalization.
#pragma once

#include "core/mocap/preprocessing/normalization.h"
#include "core/tensor/tensor.h"

namespace motion::testing_support {

// Mean 0 and stddev 1 on all 48 features: normalised values are metres.
FeatureNormalization identity_normalization();

// The same values in float.
TensorF to_float(const TensorD& x);

}  // namespace motion::testing_support
