#include "server/generate_request.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/generate/generator_model.h"
#include "core/io/comma_list.h"
#include "core/mocap/naming/label_vocabulary.h"
#include "server/client_text.h"
#include "server/generated_animation.h"
#include "server/request_error.h"

namespace motion::server {
namespace {

// The study's label vocabulary (what a generator condition can name).
const std::vector<std::string>* vocabulary(const std::string& key) {
  if (key == "weight") return &weight_labels();
  if (key == "balance") return &balance_labels();
  if (key == "size") return &size_labels();
  if (key == "orientation") return &orientation_labels();
  if (key == "strategy") return &strategy_labels();
  return nullptr;
}

void check_count_and_rate(const v1::GenerateRequest& request, const Limits& limits) {
  if (request.count() == 0) throw invalid_argument("count: must be >= 1");
  if (request.count() > limits.max_count) {
    throw invalid_argument("count: " + std::to_string(request.count()) + " exceeds the limit of " +
                           std::to_string(limits.max_count) + " per request");
  }
  const double rate = request.output_frame_rate_hz();
  if (!std::isfinite(rate) || (rate != 0 && (rate < limits.min_output_rate_hz || rate > limits.max_output_rate_hz))) {
    throw invalid_argument("output_frame_rate_hz: must be 0 (native) or in [" + number_text(limits.min_output_rate_hz) +
                           ", " + number_text(limits.max_output_rate_hz) + "] Hz (got " + number_text(rate) + ")");
  }
  if (request.has_truncation()) {
    try {
      check_truncation(request.truncation(), "truncation");
    } catch (const std::invalid_argument& e) {
      throw invalid_argument(e.what());
    }
  }
}

void check_placement(const v1::Placement& p, const Limits& limits) {
  if (!std::isfinite(p.bowl_start_x_m()) || !std::isfinite(p.bowl_start_y_m()) || !std::isfinite(p.facing_rad())) {
    throw invalid_argument("placement: every field must be finite");
  }
  if (std::abs(p.bowl_start_x_m()) > limits.max_abs_position_m ||
      std::abs(p.bowl_start_y_m()) > limits.max_abs_position_m) {
    throw invalid_argument("placement: bowl_start_x_m and bowl_start_y_m must be within +-" +
                           std::to_string(limits.max_abs_position_m) + " m, the limit");
  }
  if (std::abs(p.facing_rad()) > 1000) throw invalid_argument("placement.facing_rad: must be within +-1000 rad");
}

void check_study_labels(const v1::GenerateRequest& request) {
  for (const auto& [key, value] : request.labels()) {
    const std::vector<std::string>* allowed = vocabulary(key);
    if (!allowed) {
      throw invalid_argument("labels: unknown label '" + client_text(key) +
                             "' (weight, balance, size, orientation, strategy)");
    }
    if (!is_one_of(value, *allowed)) {
      throw invalid_argument("labels[" + key + "]: unknown value '" + client_text(value) + "' (" +
                             join_list(*allowed, ", ") + ")");
    }
  }
}

}  // namespace

void check_generate_request(const v1::GenerateRequest& request, const Limits& limits) {
  check_count_and_rate(request, limits);
  check_placement(request.placement(), limits);
  check_study_labels(request);
  if (request.has_animation()) check_animation_request(request.animation(), "animation");
}

GenerationRequest generation_request(const v1::GenerateRequest& request, const GeneratorBackend& generator) {
  GenerationRequest g;
  for (const auto& entry : generator.label_schema()) {
    const auto it = request.labels().find(entry.name);
    if (it == request.labels().end() && entry.default_value.empty()) {
      throw invalid_argument("labels: '" + entry.name + "' is required by generator " + generator.name() + " (" +
                             join_list(entry.values, ", ") + ")");
    }
    const std::string& value = it == request.labels().end() ? entry.default_value : it->second;
    if (!is_one_of(value, entry.values)) {
      throw invalid_argument("labels[" + entry.name + "]: generator " + generator.name() + " does not know '" + value +
                             "' (" + join_list(entry.values, ", ") + ")");
    }
    g.labels[entry.name] = value;  // a label left out takes the generator's default
  }
  for (const auto& [key, value] : request.labels()) {
    if (!g.labels.count(key)) {
      throw invalid_argument("labels: generator " + generator.name() + " is not conditioned on '" + key + "'");
    }
  }
  const v1::Placement& p = request.placement();
  g.seed = request.seed();
  g.count = request.count();
  g.output_rate_hz = request.output_frame_rate_hz();
  if (request.has_truncation()) g.truncation = request.truncation();
  g.place = request.has_placement();
  g.bowl_start_x_m = p.bowl_start_x_m();
  g.bowl_start_y_m = p.bowl_start_y_m();
  g.facing_rad = p.facing_rad();
  return g;
}

}  // namespace motion::server
