// The promotion gate of a classifier model folder: a new version serves only
// when its accuracy on the folder's reference evaluation set is at least the
// serving version's minus a tolerance. The reference set is fixed per model
// and stored with it, <model dir>/reference.json:
//   {"simulated": {"seed": 6174, "participants": 3}, "tolerance": 0.02}
// a simulated corpus generated deterministically from its seed (the current
// simulator; both versions are measured on the same trials at the time of
// the decision). A training run on that corpus seed is refused: the
// reference set is never trained on.
//
// A refused version is still published (stored unserved): versions.json
// lists it under "unserved" and labels it "candidate", written before the
// version folder appears, so no reload ever serves it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "core/classify/classifier_model.h"
#include "core/io/checkpoint.h"
#include "core/io/version_policy.h"
#include "core/mocap/trial.h"

namespace motion {

inline constexpr const char* kReferenceFileName = "reference.json";
inline constexpr const char* kCandidateLabel = "candidate";

struct ReferenceSet {
  uint64_t seed = 0;
  int participants = 3;     // 1..13
  double tolerance = 0.02;  // accuracy, 0..1
  std::string describe() const;
};

// The folder's reference set, or none without reference.json. Throws
// std::invalid_argument naming the file and key when it is malformed.
std::optional<ReferenceSet> read_reference_set(const std::string& model_dir);

// The reference corpus's raw trials (simulated from its seed); for a model of a
// tracker's point set, as that tracker records them (the default effects of
// tracker_trial.h) and read through their virtual markers.
std::vector<Trial> reference_trials(const ReferenceSet& reference, std::stop_token stop = {},
                                    PointSet point_set = PointSet::kMarkers);

// Share of the trials (that the model's preprocessing accepts and that carry
// a label of its task) classified correctly.
double reference_accuracy(const ClassifierModel& model, const std::vector<Trial>& trials);

struct PromotionDecision {
  bool serve = false;   // publish as a serving version
  bool forced = false;  // refused, but `force` overrode it
  std::string reason;   // both figures when measured
  int64_t serving_version = 0;
  double candidate_accuracy = -1;  // -1: not measured
  double serving_accuracy = -1;
  double tolerance = 0;
  std::string reference;  // ReferenceSet::describe()
};

struct GateInput {
  std::string model_dir;
  const ClassifierModel* candidate = nullptr;
  const ClassifierModel* serving = nullptr;  // the version serving now (null: none)
  int64_t serving_version = 0;
  std::optional<uint64_t> training_corpus_seed;  // the simulated corpus trained on, if any
  bool force = false;
};

// Decides; `trials` are the reference trials (empty: read and simulate them
// when needed).
PromotionDecision decide_promotion(const GateInput& input, std::vector<Trial> trials = {});

// The classifier a motiond with `default_policy` and `default_label` would
// serve by default from `model_dir` (loading versions as it does, newest
// first within the policy), or none.
struct ServingOnDisk {
  int64_t version = 0;
  std::shared_ptr<const ClassifierModel> model;
};
std::optional<ServingOnDisk> serving_classifier_on_disk(const std::string& model_dir,
                                                        const VersionPolicy& default_policy = {},
                                                        const std::string& default_label = "stable");

// The decision for a generator, which has no reference set: it serves only
// when `model_dir` has no version yet, or by `force`; otherwise it is a
// candidate (label it, e.g. canary, to try it).
PromotionDecision generator_promotion(const std::string& model_dir, bool force);

// publish_model_version through the decision: a refused version is written
// to versions.json as unserved and labelled candidate before its folder
// appears. What versions.json says of the new version's number before then
// (left by a publish killed between those two steps) is forgotten, so a
// version that passed is never kept unserved by it. Returns the version.
int64_t publish_with_decision(const std::string& model_dir, const Checkpoint& checkpoint,
                              const std::vector<std::pair<std::string, std::string>>& extra_files,
                              const PromotionDecision& decision);

}  // namespace motion
