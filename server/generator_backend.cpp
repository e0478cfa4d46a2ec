#include "server/generator_backend.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/generate/scene_condition.h"
#include "core/mocap/preprocessing/sampling.h"
#include "core/ops/gemm_invariant.h"
#include "core/random/random.h"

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

std::vector<std::vector<GeneratedSequence>> GeneratorBackend::generate_batch(
    const std::vector<const GenerationRequest*>& requests) const {
  std::vector<std::vector<GeneratedSequence>> out;
  out.reserve(requests.size());
  for (const GenerationRequest* r : requests) out.push_back(generate(*r));
  return out;
}

namespace {

class ModelGeneratorBackend final : public GeneratorBackend {
 public:
  ModelGeneratorBackend(std::string name, int64_t version, std::shared_ptr<const GeneratorModel> model)
      : name_(std::move(name)), version_(version), model_(std::move(model)) {
    for (const ConditionField& f : model_->schema().fields()) schema_.push_back({f.name, f.values, f.default_value});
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
    return std::move(generate_batch({&r}).front());
  }

  // Every request's motions in one call of the network, with the
  // batch-invariant GEMM (so a motion's bits do not depend on its batch),
  // then split back, each request's motions named and placed as its own.
  std::vector<std::vector<GeneratedSequence>> generate_batch(
      const std::vector<const GenerationRequest*>& requests) const override {
    std::vector<ConditionLabels> labels;
    std::vector<uint64_t> seeds;
    for (const GenerationRequest* r : requests) {
      ConditionLabels l = r->labels;
      l.insert(r->scene.begin(), r->scene.end());
      for (uint32_t i = 0; i < r->count; ++i) {
        labels.push_back(l);
        seeds.push_back(derive_seed(r->seed, i));
      }
    }
    std::vector<GeneratedMotion> motions;
    {
      const BatchInvariantGemm invariant;
      const GenerationRequest& first = *requests.front();
      motions = model_->generate_seeded(labels, seeds, first.output_rate_hz, first.truncation);
    }
    std::vector<std::vector<GeneratedSequence>> out(requests.size());
    std::size_t next = 0;
    for (std::size_t q = 0; q < requests.size(); ++q) {
      const GenerationRequest& r = *requests[q];
      for (uint32_t i = 0; i < r.count; ++i) {
        GeneratedMotion& m = motions[next++];
        m.trial.id = "generated-" + std::to_string(i);
        const double turn = r.face_heading ? r.facing_rad - pelvis_heading(m.trial, 0) : r.facing_rad;
        if (r.place) apply_placement(m.trial, r.bowl_start_x_m, r.bowl_start_y_m, turn);
        out[q].push_back({std::move(m.trial), m.duration_s});
      }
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
