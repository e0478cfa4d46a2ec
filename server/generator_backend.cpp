#include "server/generator_backend.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/generate/scene_condition.h"
#include "core/mocap/sampling.h"

namespace motion::server {

void apply_placement(Trial& trial, double x, double y, double facing_rad) {
  const int64_t bowl = trial.marker_index("BOWL");
  if (bowl < 0 || trial.frames < 1) throw std::invalid_argument("placement: the motion has no BOWL marker");
  const double bx = trial.at(0, bowl, 0), by = trial.at(0, bowl, 1);
  if (!std::isfinite(bx) || !std::isfinite(by)) {
    throw std::invalid_argument("placement: the motion's first BOWL sample is a gap");
  }
  const double c = std::cos(facing_rad), s = std::sin(facing_rad);
  for (std::size_t i = 0; i + 2 < trial.positions.size(); i += 3) {
    const double px = trial.positions[i] - bx, py = trial.positions[i + 1] - by;
    trial.positions[i] = c * px - s * py + x;
    trial.positions[i + 1] = s * px + c * py + y;
  }
}

namespace {

class ModelGeneratorBackend final : public GeneratorBackend {
 public:
  ModelGeneratorBackend(std::string name, int64_t version, std::shared_ptr<const GeneratorModel> model)
      : name_(std::move(name)), version_(version), model_(std::move(model)) {
    for (const ConditionField& f : model_->schema().fields()) schema_.push_back({f.name, f.values});
  }

  std::string name() const override { return name_; }
  int64_t version() const override { return version_; }
  std::vector<LabelSchemaEntry> label_schema() const override { return schema_; }
  int64_t max_frames(double output_rate_hz) const override {
    if (output_rate_hz <= 0) return kStudySequenceFrames;
    return static_cast<int64_t>(std::floor(model_->durations.max_s() * output_rate_hz)) + 1;
  }
  std::vector<SceneInput> scene_inputs() const override { return model_->schema().scene_inputs(); }
  std::map<std::string, std::string> provenance() const override {
    std::map<std::string, std::string> p = model_->provenance;
    p["variant"] = to_string(model_->variant());
    p["condition"] = model_->schema().describe();
    std::ostringstream truncation;
    truncation << model_->default_truncation;
    p["truncation"] = truncation.str();
    return p;
  }

  std::vector<GeneratedSequence> generate(const GenerationRequest& r) const override {
    std::map<std::string, std::string> labels = r.labels;
    labels.insert(r.scene.begin(), r.scene.end());
    std::vector<GeneratedMotion> motions =
        model_->generate(labels, r.seed, static_cast<int64_t>(r.count), r.output_rate_hz, r.truncation);
    std::vector<GeneratedSequence> out;
    out.reserve(motions.size());
    for (GeneratedMotion& m : motions) {
      const double turn = r.face_heading ? r.facing_rad - pelvis_heading(m.trial, 0) : r.facing_rad;
      if (r.place) apply_placement(m.trial, r.bowl_start_x_m, r.bowl_start_y_m, turn);
      out.push_back({std::move(m.trial), m.duration_s});
    }
    return out;
  }

 private:
  std::string name_;
  int64_t version_;
  std::shared_ptr<const GeneratorModel> model_;
  std::vector<LabelSchemaEntry> schema_;
};

}  // namespace

std::shared_ptr<const GeneratorBackend> make_generator_backend(std::string name, int64_t version,
                                                               std::shared_ptr<const GeneratorModel> model) {
  return std::make_shared<const ModelGeneratorBackend>(std::move(name), version, std::move(model));
}

}  // namespace motion::server
