#include "core/generate/scene_loss.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/generate/scene_condition.h"
#include "core/mocap/naming/markers.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"

namespace motion {
namespace {

constexpr int kLasi = 7, kRasi = 8, kLpsi = 9, kRpsi = 10, kBowl = 15;

// Marker m's axis a at `frame` in metres: (B, 1, 1).
TensorF coordinate(const TensorF& motions, const FeatureNormalization& n, int m, int a, int64_t frame) {
  const auto column = static_cast<std::size_t>(3 * m + a);
  const TensorF x = slice(slice(motions, 2, static_cast<int64_t>(column), 1), 1, frame, 1);
  return add_scalar(mul_scalar(x, static_cast<float>(n.stddev()[column])), static_cast<float>(n.mean()[column]));
}

// Scene input `i` of each condition row, in metres, as a constant (B, 1, 1).
TensorF requested(const TensorF& conditions, const SceneInput& input, int64_t column) {
  const int64_t b = conditions.size(0), c = conditions.size(1);
  std::vector<float> values(static_cast<std::size_t>(b));
  for (int64_t k = 0; k < b; ++k) {
    const double y = conditions.data()[k * c + column];
    values[static_cast<std::size_t>(k)] = static_cast<float>(input.lo + 0.5 * (y + 1.0) * (input.hi - input.lo));
  }
  return TensorF::from_vector({b, 1, 1}, std::move(values));
}

// Throws unless the schema has the scene inputs in their order and the tensors their shapes.
void check_scene_loss_inputs(const char* loss, const TensorF& motions, const TensorF& conditions,
                             const ConditionSchema& schema, const FeatureNormalization& normalization) {
  const auto& inputs = schema.scene_inputs();
  bool named = inputs.size() == kSceneInputs;
  for (std::size_t i = 0; named && i < inputs.size(); ++i) named = inputs[i].name == scene_input_names()[i];
  if (!named) throw std::invalid_argument(std::string(loss) + ": the schema has no scene inputs");
  if (motions.dim() != 3 || motions.size(2) != kFeatureCount || motions.size(1) < 2 || conditions.dim() != 2 ||
      conditions.size(0) != motions.size(0) || conditions.size(1) != schema.dim()) {
    throw std::invalid_argument(std::string(loss) + ": motions (B, T, 48) and conditions (B, c) are needed");
  }
  if (normalization.features() != kFeatureCount) throw std::invalid_argument(std::string(loss) + ": no normalisation");
}

// The BOWL marker's height above its table for each condition row's size, as a constant (B, 1, 1).
TensorF marker_above_table(const TensorF& conditions, const ConditionSchema& schema) {
  int64_t column = 0;
  const ConditionField* size = nullptr;
  for (const ConditionField& f : schema.fields()) {
    if (f.name == "size") {
      size = &f;
      break;
    }
    column += static_cast<int64_t>(f.values.size());
  }
  if (!size) throw std::invalid_argument("scene_height_loss: the condition has no size field");
  const int64_t b = conditions.size(0), c = conditions.size(1);
  std::vector<float> values(static_cast<std::size_t>(b));
  for (int64_t k = 0; k < b; ++k) {
    const float* one_hot = conditions.data() + k * c + column;
    const auto chosen = std::max_element(one_hot, one_hot + size->values.size()) - one_hot;
    values[static_cast<std::size_t>(k)] =
        static_cast<float>(bowl_marker_above_table_m(size->values[static_cast<std::size_t>(chosen)]));
  }
  return TensorF::from_vector({b, 1, 1}, std::move(values));
}

}  // namespace

TensorF scene_end_loss(const TensorF& motions, const TensorF& conditions, const ConditionSchema& schema,
                       const FeatureNormalization& normalization) {
  check_scene_loss_inputs("scene_end_loss", motions, conditions, schema, normalization);
  const auto& inputs = schema.scene_inputs();
  const int64_t last = motions.size(1) - 1;
  auto at = [&](int m, int a, int64_t frame) { return coordinate(motions, normalization, m, a, frame); };
  const TensorF lx = sub(add(at(kLasi, 0, 0), at(kLpsi, 0, 0)), add(at(kRasi, 0, 0), at(kRpsi, 0, 0)));
  const TensorF ly = sub(add(at(kLasi, 1, 0), at(kLpsi, 1, 0)), add(at(kRasi, 1, 0), at(kRpsi, 1, 0)));
  const TensorF length = sqrt(add_scalar(add(square(lx), square(ly)), 1e-8f));
  const TensorF dx = sub(at(kBowl, 0, last), at(kBowl, 0, 0)), dy = sub(at(kBowl, 1, last), at(kBowl, 1, 0));
  const TensorF forward = div(sub(mul(dx, ly), mul(dy, lx)), length);
  const TensorF left = div(add(mul(dx, lx), mul(dy, ly)), length);
  const int64_t offset = schema.dim() - kSceneInputs;
  const TensorF ex = sub(forward, requested(conditions, inputs[0], offset));
  const TensorF ey = sub(left, requested(conditions, inputs[1], offset + 1));
  return mean(add(square(ex), square(ey)));
}

TensorF scene_height_loss(const TensorF& motions, const TensorF& conditions, const ConditionSchema& schema,
                          const FeatureNormalization& normalization) {
  check_scene_loss_inputs("scene_height_loss", motions, conditions, schema, normalization);
  const TensorF above = marker_above_table(conditions, schema);
  const auto& inputs = schema.scene_inputs();
  const int64_t offset = schema.dim() - kSceneInputs, last = motions.size(1) - 1;
  const TensorF start =
      sub(sub(coordinate(motions, normalization, kBowl, 2, 0), above), requested(conditions, inputs[2], offset + 2));
  const TensorF end =
      sub(sub(coordinate(motions, normalization, kBowl, 2, last), above), requested(conditions, inputs[3], offset + 3));
  return mean(add(square(start), square(end)));
}

}  // namespace motion
