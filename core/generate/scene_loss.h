// A geometric loss that takes the bowl where the scene asks, for the
// generator's loss (wgan_trainer.h, scene_weight) of a generator with scene
// inputs (scene_condition.h).
//
// For each generated motion, the bowl's end relative to its start in the
// person's start frame, as measure_scene reads it, against the request in the
// motion's condition vector (its scene inputs decoded back to metres):
//   L = mean_b |e_b - r_b|^2    (m^2, horizontal)
// with e the BOWL marker's last minus first horizontal position turned by the
// pelvis heading at the first frame (the heading from the waist markers'
// left direction, normalised), all differentiable in the generated values
// after the model's z-scoring is undone.
//
// The table heights (scene_height_loss), for a generator whose condition
// also carries the bowl's size (the schema's "size" field): the BOWL
// marker's first and last height less its height above the table for the
// motion's size (bowl_marker_above_table_m), against the requested start and
// end table heights:
//   L = mean_b (z_first,b - o_b - h_start,b)^2 + (z_last,b - o_b - h_end,b)^2    (m^2)
// Without the size the marker's height above its table is unknown, and the
// heights are left to the critic.
#pragma once

#include "core/generate/condition_schema.h"
#include "core/mocap/preprocessing/normalization.h"
#include "core/tensor/tensor.h"

namespace motion {

// motions (B, T, 48) normalised with `normalization`, conditions (B, schema.dim())
// -> scalar (m^2). Throws std::invalid_argument for a schema without the
// scene inputs or tensors of other shapes.
TensorF scene_end_loss(const TensorF& motions, const TensorF& conditions, const ConditionSchema& schema,
                       const FeatureNormalization& normalization);
// The same shapes -> scalar (m^2); also throws for a schema without the size field.
TensorF scene_height_loss(const TensorF& motions, const TensorF& conditions, const ConditionSchema& schema,
                          const FeatureNormalization& normalization);

}  // namespace motion
