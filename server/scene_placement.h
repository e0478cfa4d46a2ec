// A Generate request's scene (Placement.bowl_end_*, *_table_height_m) as the
// generator's scene inputs (core/generate/scene_condition.h).
//
// The end is asked for relative to the start in the person's start frame:
// the lab vector from (bowl_start_x_m, bowl_start_y_m) to (bowl_end_x_m,
// bowl_end_y_m) turned by -facing_rad. Each value must lie within the
// generator's trained range for it: INVALID_ARGUMENT naming the Placement
// field and the range. Any scene field for a generator without scene inputs
// is FAILED_PRECONDITION; a non-finite value, one end coordinate without the
// other or an end farther than max_abs_position_m is INVALID_ARGUMENT.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/generate/condition_schema.h"
#include "motion/v1/motion.pb.h"

namespace motion::server {

// The scene labels (input name -> decimal text) of the placement's fields; empty
// when it sets none (the generator then uses its defaults).
std::map<std::string, std::string> scene_labels(const v1::Placement& placement, const std::vector<SceneInput>& inputs,
                                                const std::string& generator, double max_abs_position_m);

// True when the placement sets a scene field.
bool has_scene(const v1::Placement& placement);

}  // namespace motion::server
