#include "core/classify/promotion_gate.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/classify/classifier_run.h"
#include "core/eval/classification_metrics.h"
#include "core/io/atomic_file.h"
#include "core/io/model_repository.h"
#include "core/mocap/dataset/splits.h"
#include "core/mocap/naming/point_sets.h"
#include "core/sim/corpus.h"

namespace motion {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string figure(double accuracy) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", accuracy);
  return buf;
}

ReferenceSet parse_reference(const json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": must be a JSON object");
  ReferenceSet r;
  const json* simulated = j.contains("simulated") ? &j.at("simulated") : nullptr;
  if (!simulated || !simulated->is_object() || !simulated->contains("seed") ||
      !simulated->at("seed").is_number_unsigned()) {
    throw std::invalid_argument(source + ": simulated.seed: a simulated corpus seed (a whole number) is required");
  }
  r.seed = simulated->at("seed").get<uint64_t>();
  if (simulated->contains("participants")) {
    const json& p = simulated->at("participants");
    if (!p.is_number_integer() || p.get<int>() < 1 || p.get<int>() > 13) {
      throw std::invalid_argument(source + ": simulated.participants: must be 1..13");
    }
    r.participants = p.get<int>();
  }
  if (j.contains("tolerance")) {
    const json& t = j.at("tolerance");
    if (!t.is_number() || t.get<double>() < 0 || t.get<double>() > 1) {
      throw std::invalid_argument(source + ": tolerance: must be an accuracy difference in [0, 1]");
    }
    r.tolerance = t.get<double>();
  }
  return r;
}

}  // namespace

std::string ReferenceSet::describe() const {
  return "simulated corpus seed " + std::to_string(seed) + " (" + std::to_string(participants) + " participants)";
}

std::optional<ReferenceSet> read_reference_set(const std::string& model_dir) {
  const fs::path path = fs::path(model_dir) / kReferenceFileName;
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  json j;
  try {
    j = json::parse(read_file_bytes(path.string()));
  } catch (const json::exception& e) {
    throw std::invalid_argument(path.string() + ": not JSON: " + e.what());
  }
  return parse_reference(j, path.string());
}

std::vector<Trial> reference_trials(const ReferenceSet& reference, std::stop_token stop, PointSet point_set) {
  sim::SimulatorConfig config;
  config.seed = reference.seed;
  config.participants = reference.participants;
  config.tracker.point_set = point_set;
  const sim::CorpusPlan plan = sim::plan_corpus(config);
  std::vector<Trial> trials;
  trials.reserve(plan.trials.size());
  for (std::size_t i = 0; i < plan.trials.size() && !stop.stop_requested(); ++i) {
    Trial t = sim::simulate_corpus_trial(plan, i);
    trials.push_back(point_set == PointSet::kMarkers ? std::move(t) : canonical_from_joints(t, point_set));
  }
  return trials;
}

double reference_accuracy(const ClassifierModel& model, const std::vector<Trial>& trials) {
  const PreparedCorpus corpus = prepare_corpus(trials, model.preprocessing);
  std::vector<const PreparedTrial*> subset;
  for (const auto& t : corpus.trials)
    if (task_class_index(model.task(), t.labels) >= 0) subset.push_back(&t);
  if (subset.empty()) throw std::invalid_argument("the reference set has no usable trial for this task");
  const LabelledSequences data = labelled_sequences(subset, model.task(), model.normalization);
  std::vector<int64_t> predicted;
  for (const auto& p : model.probabilities_normalized(data.x)) {
    predicted.push_back(std::max_element(p.begin(), p.end()) - p.begin());
  }
  return classification_metrics(data.labels, predicted, static_cast<int64_t>(model.classes().size())).accuracy;
}

PromotionDecision decide_promotion(const GateInput& input, std::vector<Trial> trials) {
  PromotionDecision d;
  d.serving_version = input.serving_version;
  if (!input.serving) {
    d.serve = true;
    d.reason = "no version serves yet";
    return d;
  }
  const std::string serving = "serving version " + std::to_string(input.serving_version);
  const std::optional<ReferenceSet> reference = read_reference_set(input.model_dir);
  if (!reference) {
    d.reason = "no reference evaluation set (" + (fs::path(input.model_dir) / kReferenceFileName).string() +
               ") to compare with " + serving;
  } else if (input.training_corpus_seed && *input.training_corpus_seed == reference->seed) {
    d.reference = reference->describe();
    d.reason =
        "trained on the reference corpus (seed " + std::to_string(reference->seed) + "), which is never trained on";
  } else {
    d.reference = reference->describe();
    d.tolerance = reference->tolerance;
    if (trials.empty()) trials = reference_trials(*reference, {}, input.candidate->preprocessing.point_set);
    d.candidate_accuracy = reference_accuracy(*input.candidate, trials);
    d.serving_accuracy = reference_accuracy(*input.serving, trials);
    d.serve = d.candidate_accuracy >= d.serving_accuracy - d.tolerance;
    d.reason = std::string(d.serve ? "passed" : "refused") + ": reference accuracy " + figure(d.candidate_accuracy) +
               (d.serve ? " >= " : " < ") + figure(d.serving_accuracy) + " of " + serving + " minus tolerance " +
               figure(d.tolerance) + " on the " + d.reference;
  }
  if (!d.serve && input.force) {
    d.serve = true;
    d.forced = true;
    d.reason += "; published as serving by force";
  }
  return d;
}

std::optional<ServingOnDisk> serving_classifier_on_disk(const std::string& model_dir,
                                                        const VersionPolicy& default_policy,
                                                        const std::string& default_label) {
  const VersionConfig config = read_version_config(model_dir);
  std::optional<ServingOnDisk> serving;
  const auto loads = [&](int64_t v) {
    try {
      const std::string path = (fs::path(model_dir) / std::to_string(v) / kModelFileName).string();
      serving = ServingOnDisk{v, std::make_shared<const ClassifierModel>(ClassifierModel::load(path))};
      return true;
    } catch (const std::exception&) {
      return false;  // a version that does not load does not serve
    }
  };
  if (!default_version(config.policy.value_or(default_policy), config, model_versions(model_dir), default_label, loads))
    return std::nullopt;
  return serving;
}

PromotionDecision generator_promotion(const std::string& model_dir, bool force) {
  PromotionDecision d;
  const std::vector<int64_t> versions = model_versions(model_dir);
  d.serving_version = versions.empty() ? 0 : versions.back();
  d.serve = versions.empty() || force;
  d.forced = !versions.empty() && force;
  d.reason = versions.empty() ? "no version serves yet"
                              : "generators have no reference gate: a new version into a folder with versions is a "
                                "candidate (label it, e.g. canary, to try it; docs/operations.md)";
  if (d.forced) d.reason += "; published as serving by force";
  return d;
}

namespace {

// `config` without what a publish that died before its rename wrote about
// `version` (unserved, the candidate label): the number is free again.
VersionConfig without_unpublished_version(VersionConfig config, int64_t version) {
  std::erase(config.unserved, version);
  const auto candidate = config.labels.find(kCandidateLabel);
  if (candidate != config.labels.end() && candidate->second == version) config.labels.erase(candidate);
  return config;
}

}  // namespace

int64_t publish_with_decision(const std::string& model_dir, const Checkpoint& checkpoint,
                              const std::vector<std::pair<std::string, std::string>>& extra_files,
                              const PromotionDecision& decision) {
  fs::create_directories(model_dir);
  const VersionConfig before = read_version_config(model_dir);
  if (decision.serve) {
    const auto forget_stale = [&](int64_t version) {
      const VersionConfig config = without_unpublished_version(before, version);
      if (!(config == before)) write_version_config(model_dir, config);
    };
    return publish_model_version(model_dir, checkpoint, extra_files, forget_stale);
  }
  const auto unserve = [&](int64_t version) {
    VersionConfig config = without_unpublished_version(before, version);
    config.unserved.push_back(version);
    std::sort(config.unserved.begin(), config.unserved.end());
    config.labels[kCandidateLabel] = version;
    write_version_config(model_dir, config);
  };
  try {
    return publish_model_version(model_dir, checkpoint, extra_files, unserve);
  } catch (...) {
    write_version_config(model_dir, before);
    throw;
  }
}

}  // namespace motion
