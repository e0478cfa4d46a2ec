#include "tests/support/classifier_fixtures.h"

#include "core/mocap/dataset/synthetic_carry.h"

namespace motion::testing_support {

ClassifierModel fitted_classifier(Task task, uint64_t seed) {
  ClassifierModel model(task, ClassifierArchitecture::kHierarchical, seed);
  const PreparedSequence p = prepare_for_classification(make_synthetic_carry(), model.preprocessing);
  model.normalization = FeatureNormalization::fit({p.features, p.features * 1.01f});
  model.provenance["corpus"] = "test";
  model.provenance["validation_accuracy"] = "0.5";
  return model;
}

ClassifierModel constant_classifier(Task task, int64_t k) {
  Checkpoint c = fitted_classifier(task).to_checkpoint();
  for (auto& [name, tensor] : c.tensors) {
    if (name != "out.bias") continue;
    for (int64_t i = 0; i < tensor.numel(); ++i) tensor.data()[i] = i == k ? 1e4f : 0.0f;
  }
  return ClassifierModel::from_checkpoint(c, "constant-" + std::to_string(k));
}

}  // namespace motion::testing_support
