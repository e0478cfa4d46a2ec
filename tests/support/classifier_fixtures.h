// Small classifier fixtures shared by the gate, registry and server tests:
// untrained classifiers whose normalisation is fitted on a synthetic carry,
// and ones that answer one class whatever the input.
#pragma once

#include <cstdint>

#include "core/classify/classifier_model.h"

namespace motion::testing_support {

// Networks from `seed`; provenance corpus "test", validation_accuracy "0.5".
ClassifierModel fitted_classifier(Task task = Task::kBalance, uint64_t seed = 3);

// A fitted_classifier whose output bias makes it answer class `k` for every input.
ClassifierModel constant_classifier(Task task, int64_t k);

}  // namespace motion::testing_support
