#include "server/scene_placement.h"

#include <cmath>
#include <optional>

#include "core/generate/scene_condition.h"
#include "server/client_text.h"
#include "server/request_error.h"

namespace motion::server {
namespace {

struct SceneField {
  const char* placement_field;
  std::optional<double> value;
};

// The input named `name`, or null.
const SceneInput* input_named(const std::vector<SceneInput>& inputs, const std::string& name) {
  for (const SceneInput& i : inputs)
    if (i.name == name) return &i;
  return nullptr;
}

void check_range(const SceneInput* input, double value, const std::string& field, const std::string& what,
                 const std::string& generator) {
  if (!input) {
    throw RequestError(grpc::StatusCode::FAILED_PRECONDITION,
                       "placement." + field + ": generator " + generator + " has no scene input " + what);
  }
  if (value < input->lo || value > input->hi) {
    throw invalid_argument("placement." + field + ": " + what + " " + number_text(value) + " m is outside generator " +
                           generator + "'s trained range [" + number_text(input->lo) + ", " + number_text(input->hi) +
                           "] m");
  }
}

}  // namespace

bool has_scene(const v1::Placement& p) {
  return p.has_bowl_end_x_m() || p.has_bowl_end_y_m() || p.has_start_table_height_m() || p.has_end_table_height_m();
}

std::map<std::string, std::string> scene_labels(const v1::Placement& p, const std::vector<SceneInput>& inputs,
                                                const std::string& generator, double max_abs_position_m) {
  std::map<std::string, std::string> labels;
  if (!has_scene(p)) return labels;
  if (inputs.empty()) {
    throw RequestError(grpc::StatusCode::FAILED_PRECONDITION,
                       "placement: generator " + generator +
                           " has no scene inputs (bowl_end_*, *_table_height_m need a generator trained with them)");
  }
  const SceneField fields[] = {
      {"bowl_end_x_m", p.has_bowl_end_x_m() ? std::optional(p.bowl_end_x_m()) : std::nullopt},
      {"bowl_end_y_m", p.has_bowl_end_y_m() ? std::optional(p.bowl_end_y_m()) : std::nullopt},
      {"start_table_height_m", p.has_start_table_height_m() ? std::optional(p.start_table_height_m()) : std::nullopt},
      {"end_table_height_m", p.has_end_table_height_m() ? std::optional(p.end_table_height_m()) : std::nullopt}};
  for (const SceneField& f : fields) {
    if (f.value && !std::isfinite(*f.value)) {
      throw invalid_argument(std::string("placement.") + f.placement_field + ": must be finite");
    }
  }
  if (p.has_bowl_end_x_m() != p.has_bowl_end_y_m()) {
    throw invalid_argument("placement: bowl_end_x_m and bowl_end_y_m go together (set both or neither)");
  }
  if (p.has_bowl_end_x_m()) {
    if (std::abs(p.bowl_end_x_m()) > max_abs_position_m || std::abs(p.bowl_end_y_m()) > max_abs_position_m) {
      throw invalid_argument("placement: bowl_end_x_m and bowl_end_y_m must be within +-" +
                             number_text(max_abs_position_m) + " m, the limit");
    }
    const double dx = p.bowl_end_x_m() - p.bowl_start_x_m(), dy = p.bowl_end_y_m() - p.bowl_start_y_m();
    const double c = std::cos(p.facing_rad()), s = std::sin(p.facing_rad());
    const double forward = c * dx + s * dy, left = -s * dx + c * dy;
    const auto& names = scene_input_names();
    check_range(input_named(inputs, names[0]), forward, "bowl_end_x_m", "the end's distance ahead of the start",
                generator);
    check_range(input_named(inputs, names[1]), left, "bowl_end_y_m", "the end's distance left of the start", generator);
    labels[names[0]] = scene_value_text(forward);
    labels[names[1]] = scene_value_text(left);
  }
  for (int k = 2; k < kSceneInputs; ++k) {
    const SceneField& f = fields[k];
    if (!f.value) continue;
    const std::string& name = scene_input_names()[static_cast<std::size_t>(k)];
    check_range(input_named(inputs, name), *f.value, f.placement_field, "the table height", generator);
    labels[name] = scene_value_text(*f.value);
  }
  return labels;
}

}  // namespace motion::server
