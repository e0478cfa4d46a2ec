// The seam where a generator model plugs into the server. The model registry
// wraps every GeneratorModel it loads from the model root (a folder whose
// latest version has model.kind = generator) in make_generator_backend; tests
// may plug in their own with ModelRegistry::set_generator. Without any
// generator, Generate validates its request and answers FAILED_PRECONDITION.
// A backend must be deterministic (same request and version, same output,
// whether the request runs alone or in a batch) and thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/generate/generator_model.h"
#include "core/mocap/trial.h"

namespace motion::server {

struct LabelSchemaEntry {
  std::string name;                 // e.g. weight
  std::vector<std::string> values;  // e.g. heavy, heaviest
  std::string default_value;        // empty: a request must give it
};

struct GenerationRequest {
  std::map<std::string, std::string> labels;  // validated against label_schema()
  uint64_t seed = 0;
  uint32_t count = 1;
  double output_rate_hz = 0;  // 0: native frames
  // Latent truncation (generator_model.h); unset: the model's default.
  std::optional<double> truncation;
  // Placement (see apply_placement); ignored unless `place`.
  bool place = false;
  double bowl_start_x_m = 0, bowl_start_y_m = 0, facing_rad = 0;
  // Scene inputs (scene_placement.h), merged into the labels. With bowl_end
  // set (`face_heading`), each motion is placed so that its pelvis faces
  // facing_rad at the first frame rather than turned by it.
  std::map<std::string, std::string> scene;
  bool face_heading = false;
};

struct GeneratedSequence {
  Trial trial;            // canonical markers, metres
  double duration_s = 0;  // of the carry
};

class GeneratorBackend {
 public:
  virtual ~GeneratorBackend() = default;
  virtual std::string name() const = 0;
  virtual int64_t version() const = 0;
  virtual std::vector<LabelSchemaEntry> label_schema() const = 0;
  virtual std::map<std::string, std::string> provenance() const { return {}; }
  // Continuous scene inputs with their trained ranges (none by default).
  virtual std::vector<SceneInput> scene_inputs() const { return {}; }
  // The most frames one generated motion can have at `output_rate_hz` (0:
  // native frames), so a request's cost is known before any work.
  virtual int64_t max_frames(double output_rate_hz) const = 0;
  // `count` motions on the canonical markers.
  virtual std::vector<GeneratedSequence> generate(const GenerationRequest& request) const = 0;
  // The motions of several requests (with the same output_rate_hz and
  // truncation) in one batch: result[r] is, bit for bit, what
  // generate(*requests[r]) returns. The default runs them one by one.
  virtual std::vector<std::vector<GeneratedSequence>> generate_batch(
      const std::vector<const GenerationRequest*>& requests) const;
};

// The rigid transform of a placement, in place: every sample p becomes
//   R(facing) * (p - b0) + (x, y, 0)   with b0 = (bowl_x(0), bowl_y(0), 0),
// R the rotation about +z by facing_rad (counter-clockwise seen from above),
// so the bowl's first sample lands at (x, y), heights are unchanged and the
// motion is turned by facing_rad about the bowl's start. NaN gaps stay NaN.
// Throws std::invalid_argument for a trial without a finite first BOWL sample.
void apply_placement(Trial& trial, double bowl_start_x_m, double bowl_start_y_m, double facing_rad);

// A loaded GeneratorModel as a backend named `name` at `version`.
std::shared_ptr<const GeneratorBackend> make_generator_backend(std::string name, int64_t version,
                                                               std::shared_ptr<const GeneratorModel> model);

}  // namespace motion::server
