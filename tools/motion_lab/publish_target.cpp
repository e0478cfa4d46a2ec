#include "tools/motion_lab/publish_target.h"

#include <filesystem>
#include <iostream>

#include "core/io/model_repository.h"

namespace motion::lab {
namespace fs = std::filesystem;

void PublishTarget::add_options(CLI::App& cmd, bool training) {
  cmd.add_flag("--force", force,
               "publish into a model folder as serving even when the promotion gate refuses (the decision is "
               "printed and written to the training log)");
  if (training) {
    cmd.add_flag("--publish-interrupted", publish_interrupted,
                 "publish a run stopped by Ctrl-C as the next version (by default it is kept as "
                 "<folder>/interrupted.ckpt only)");
  }
}

bool PublishTarget::is_file() const { return out.size() > 5 && out.substr(out.size() - 5) == ".ckpt"; }

PromotionDecision PublishTarget::classifier_decision(const ClassifierModel& model,
                                                     std::optional<uint64_t> corpus_seed) const {
  const std::optional<ServingOnDisk> serving = serving_classifier_on_disk(out);
  GateInput input;
  input.model_dir = out;
  input.candidate = &model;
  input.serving = serving ? serving->model.get() : nullptr;
  input.serving_version = serving ? serving->version : 0;
  input.training_corpus_seed = corpus_seed;
  input.force = force;
  return decide_promotion(input);
}

PromotionDecision PublishTarget::generator_decision() const { return generator_promotion(out, force); }

nlohmann::ordered_json PublishTarget::write(const Checkpoint& checkpoint,
                                            const std::vector<std::pair<std::string, std::string>>& extra_files,
                                            const PromotionDecision& decision, bool interrupted) const {
  nlohmann::ordered_json out_json;
  if (is_file()) {
    save_checkpoint(out, checkpoint);
    out_json["model"] = out;
    return out_json;
  }
  if (interrupted && !publish_interrupted) {
    fs::create_directories(out);
    const std::string path = (fs::path(out) / kInterruptedFileName).string();
    save_checkpoint(path, checkpoint);
    std::cerr << "interrupted: kept " << path << ", not published (--publish-interrupted publishes it)\n";
    out_json["model"] = path;
    out_json["published"] = false;
    return out_json;
  }
  std::vector<std::pair<std::string, std::string>> files = extra_files;
  for (auto& [name, contents] : files)
    if (name == "training.log") contents += "# promotion gate: " + decision.reason + "\n";
  const int64_t version = publish_with_decision(out, checkpoint, files, decision);
  std::cerr << "promotion gate: " << decision.reason << "\n";
  out_json["model"] = out + "/" + std::to_string(version) + "/" + kModelFileName;
  out_json["published"] = true;
  out_json["serving"] = decision.serve;
  out_json["gate"] = {{"reason", decision.reason},
                      {"forced", decision.forced},
                      {"serving_version", decision.serving_version},
                      {"candidate_accuracy", decision.candidate_accuracy},
                      {"serving_accuracy", decision.serving_accuracy},
                      {"tolerance", decision.tolerance},
                      {"reference", decision.reference}};
  return out_json;
}

}  // namespace motion::lab
