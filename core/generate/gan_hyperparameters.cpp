#include "core/generate/gan_hyperparameters.h"

#include <charconv>
#include <cmath>
#include <cstdint>

#include "core/eval/motion_plausibility.h"
#include "core/generate/swing_lift_loss.h"

namespace motion {

// The help texts of foot_contact_lift_cm and swing_lift_weight quote these.
static_assert(kPlantedHeight == 0.02, "foot_contact_lift_cm's help says 2 cm");
static_assert(kSwingStepCm == 1.5 && kSwingLiftCm == 2.5, "swing_lift_weight's help says 1.5 cm and 2.5 cm");

std::string gan_number_text(double value) {
  if (value == std::trunc(value) && std::abs(value) < 1e15) return std::to_string(static_cast<int64_t>(value));
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

std::string gan_range_text(const GanHyperparameter& h) {
  return (h.above_min ? "(" : "[") + gan_number_text(h.min) + ", " + gan_number_text(h.max) + "]";
}

void check_gan_hyperparameter(const GanHyperparameter& h, double value) {
  const bool inside = std::isfinite(value) && (h.above_min ? value > h.min : value >= h.min) && value <= h.max;
  if (!inside) {
    throw std::invalid_argument("must be in " + gan_range_text(h) + " (got " + gan_number_text(value) + ")");
  }
  if (h.integer && value != std::trunc(value)) {
    throw std::invalid_argument("must be a whole number in " + gan_range_text(h) + " (got " + gan_number_text(value) +
                                ")");
  }
}

std::string gan_hyperparameter_text_problem(const GanHyperparameter& h, const std::string& text) {
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || stop != end) return "not a number: '" + text + "'";
  try {
    check_gan_hyperparameter(h, value);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace motion
