#include "server/generator_train_job.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include "core/classify/promotion_gate.h"
#include "core/generate/gan_hyperparameters.h"
#include "core/io/checkpoint.h"
#include "core/io/utc_time.h"
#include "server/client_text.h"
#include "server/request_error.h"
#include "server/train_events.h"

namespace motion::server {
namespace fs = std::filesystem;

namespace {

// 1..64 of [A-Za-z0-9._-], not starting with '.': a model folder or job id that stays inside its folder.
void check_name(const std::string& field, const std::string& name) {
  bool ok = !name.empty() && name.size() <= 64 && name[0] != '.';
  for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-');
  if (!ok) {
    throw invalid_argument("generator." + field + ": '" + client_text(name) +
                           "' must be 1 to 64 letters, digits, '.', '_' or '-', not starting with '.'");
  }
}

template <typename Parse>
auto parse_choice(const std::string& field, const std::string& text, Parse parse) {
  try {
    return parse(text);
  } catch (const std::invalid_argument& e) {
    throw invalid_argument("generator." + field + ": " + e.what());
  }
}

// A numeric field of the request as a double: its value, or the table's
// default when it is unset (a field with presence) or 0 (one without).
double requested_value(const v1::GeneratorHyperparameters& h, const GanHyperparameter& entry) {
  const google::protobuf::FieldDescriptor* field = h.GetDescriptor()->FindFieldByName(std::string(entry.name));
  if (field == nullptr) throw std::logic_error("GeneratorHyperparameters has no field " + std::string(entry.name));
  const google::protobuf::Reflection* reflection = h.GetReflection();
  if (field->has_presence() && !reflection->HasField(h, field)) return entry.default_value;
  double value = 0;
  switch (field->cpp_type()) {
    case google::protobuf::FieldDescriptor::CPPTYPE_UINT32:
      value = reflection->GetUInt32(h, field);
      break;
    case google::protobuf::FieldDescriptor::CPPTYPE_UINT64:
      value = static_cast<double>(reflection->GetUInt64(h, field));
      break;
    case google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE:
      value = reflection->GetDouble(h, field);
      break;
    default:
      throw std::logic_error("GeneratorHyperparameters." + std::string(entry.name) + " is not a number");
  }
  return !field->has_presence() && value == 0 ? entry.default_value : value;
}

// Every numeric hyperparameter of gan_hyperparameters.h that the request can set.
void plan_hyperparameters(const v1::GeneratorHyperparameters& h, GeneratorRunOptions& run) {
  for (const GanHyperparameter& entry : kGanHyperparameters) {
    if (!entry.in_proto) continue;
    try {
      set_gan_hyperparameter(run, entry, requested_value(h, entry));
    } catch (const std::invalid_argument& e) {
      throw invalid_argument("generator." + std::string(entry.name) + ": " + e.what());
    }
  }
  if (run.condition.empty() && (run.training.mismatch_weight > 0 || run.training.aux_classifier_weight > 0)) {
    throw invalid_argument(
        "generator.mismatch_weight, generator.aux_classifier_weight: need a condition (the "
        "request is unconditional)");
  }
  run.seed = h.seed() == 0 ? 1 : h.seed();
}

}  // namespace

std::string generator_job_checkpoint(const std::string& model_root, const std::string& model, const std::string& job) {
  return (fs::path(model_root) / model / ".training" / (job + ".ckpt")).string();
}

GeneratorTrainPlan plan_generator_training(const v1::GeneratorHyperparameters& h, const std::string& model_root) {
  GeneratorTrainPlan plan;
  GeneratorRunOptions& run = plan.run;
  run.variant = parse_choice("variant", h.variant().empty() ? "wgan-gp" : h.variant(), parse_gan_variant);
  run.output = parse_choice("output", h.output().empty() ? "markers" : h.output(), parse_generator_output);
  run.scale_about_floor =
      parse_choice("scale_centre", h.scale_centre().empty() ? "trunk" : h.scale_centre(), parse_scale_centre);
  if (h.unconditional() && h.condition_size() > 0) {
    throw invalid_argument("generator.condition: must be empty for an unconditional generator");
  }
  run.condition = h.unconditional()         ? std::vector<std::string>{}
                  : h.condition_size() == 0 ? std::vector<std::string>{"weight", "balance"}
                                            : std::vector<std::string>(h.condition().begin(), h.condition().end());
  if (!run.condition.empty()) {
    try {
      (void)ConditionSchema::from_field_names(run.condition);
    } catch (const std::invalid_argument& e) {
      throw invalid_argument(std::string("generator.condition: ") + e.what());
    }
  }
  if (h.has_truncation()) {
    try {
      check_truncation(h.truncation(), "generator.truncation");
    } catch (const std::invalid_argument& e) {
      throw invalid_argument(e.what());
    }
  }
  run.scene_inputs = h.scene_inputs();
  plan_hyperparameters(h, run);
  if (h.has_truncation()) run.truncation = h.truncation();
  plan.model_name = h.model().empty() ? (run.condition.empty() ? "generator" : "generator-cond") : h.model();
  check_name("model", plan.model_name);
  if (!h.resume_job().empty()) {
    check_name("resume_job", h.resume_job());
    plan.resume_job = h.resume_job();
    plan.resume_path = generator_job_checkpoint(model_root, plan.model_name, plan.resume_job);
    std::error_code ec;
    if (model_root.empty() || !fs::is_regular_file(plan.resume_path, ec)) {
      throw RequestError(grpc::StatusCode::NOT_FOUND, "generator.resume_job: no training checkpoint of job '" +
                                                          plan.resume_job + "' in model '" + plan.model_name + "'");
    }
  }
  return plan;
}

namespace {

// Publishes the trained model as the next version (a candidate into a folder with versions, unless
// force) under the registry's publish lock; 0 when stopped first.
int64_t publish_generator(const GeneratorJobSettings& s, const TrainJobContext& c, const GeneratorModel& model,
                          const std::string& log, PromotionDecision& decision) {
  const std::string dir = (fs::path(c.model_root) / s.plan.model_name).string();
  const int64_t version = c.models->publish(s.plan.model_name, [&](auto) -> int64_t {
    if (c.stop.stop_requested()) return 0;
    decision = generator_promotion(dir, s.force);
    return publish_with_decision(dir, model.to_checkpoint(), {{"training.log", log}}, decision);
  });
  spdlog::info("train job={} model={} version={} {}", c.job_id, s.plan.model_name, version, decision.reason);
  return version;
}

void set_finished(v1::TrainFinished& f, const GeneratorRunSetup& setup, const GanTrainingResult& r) {
  auto& m = *f.mutable_metrics();
  m["epochs_run"] = r.epochs_run;
  m["critic_steps"] = static_cast<double>(r.critic_steps);
  m["generator_steps"] = static_cast<double>(r.generator_steps);
  m["seconds"] = r.seconds;
  m["train_trials"] = static_cast<double>(setup.split.train.size());
  m["train_samples"] = static_cast<double>(setup.data.size());
  if (!r.history.empty()) {
    for (const char* k : {"wasserstein", "critic_loss", "generator_loss", "gradient_penalty"}) {
      m[k] = r.history.back().metrics.at(k);
    }
  }
}

}  // namespace

bool train_generator_job(const GeneratorJobSettings& s, const std::vector<Trial>& trials, const TrainJobContext& c) {
  const SynthesisCorpus corpus = prepare_synthesis_corpus(trials, [&](std::size_t done, std::size_t total) {
    v1::TrainEvent e;
    e.mutable_progress()->set_phase("data");
    e.mutable_progress()->set_ratio(0.5 + 0.5 * static_cast<double>(done) /
                                              static_cast<double>(std::max<std::size_t>(total, 1)));
    c.progress_ratio(0.2 * e.progress().ratio());
    c.emit(std::move(e));
  });
  if (corpus.trials.empty()) throw std::invalid_argument("no usable trial for the generator (all rejected)");
  if (c.stop.stop_requested()) return false;
  std::optional<GeneratorResume> resume;
  if (!s.plan.resume_path.empty()) resume = load_generator_resume(s.plan.resume_path);
  GeneratorRunSetup setup = set_up_generator_run(corpus, s.plan.run, s.corpus_description, resume ? &*resume : nullptr);
  setup.model.provenance["trained_by"] = "motiond Train " + c.job_id;
  c.emit(started_event(c.job_id, s.plan.model_name, corpus.trials.size(), corpus.rejected.size()));

  const std::string checkpoint_path = generator_job_checkpoint(c.model_root, s.plan.model_name, c.job_id);
  const std::string relative = (fs::path(s.plan.model_name) / ".training" / (c.job_id + ".ckpt")).string();
  if (!c.model_root.empty()) fs::create_directories(fs::path(checkpoint_path).parent_path());
  std::ostringstream log;
  log << "# motiond Train job " << c.job_id << ", " << now_utc() << "\n# corpus: " << s.corpus_description << ", "
      << corpus.trials.size() << " usable trials, " << corpus.rejected.size() << " rejected; "
      << setup.split.train.size() << " train (" << setup.data.size() << " samples)\n"
      << generator_training_log_header();
  const GanTrainingResult r = train_gan(
      setup.model, setup.data, setup.training,
      [&](const TrainingProgress& p) {
        c.progress_ratio(0.2 + 0.8 * (p.epochs ? static_cast<double>(p.epoch) / p.epochs : 1.0));
        c.emit(epoch_progress_event(p));
        log << generator_training_log_row(p);
      },
      c.stop,
      [&](const TrainingProgress& p, const GanResumeState& state) {
        if (c.model_root.empty()) return;
        setup.model.provenance["epochs_run"] = std::to_string(p.epoch);
        Checkpoint checkpoint = setup.model.to_checkpoint();
        state.append_to(checkpoint);
        save_checkpoint(checkpoint_path, checkpoint);
        v1::TrainEvent e;
        e.mutable_checkpoint()->set_epoch(static_cast<uint32_t>(p.epoch));
        e.mutable_checkpoint()->set_path(relative);
        put_metrics(*e.mutable_checkpoint()->mutable_metrics(), p.metrics);
        c.emit(std::move(e));
      });
  if (c.stop.stop_requested()) return false;
  finish_generator_run(setup.model, r, setup.training.epochs, false);

  v1::TrainEvent e;
  v1::TrainFinished& f = *e.mutable_finished();
  f.set_model_name(s.plan.model_name);
  set_finished(f, setup, r);
  if (s.publish) {
    PromotionDecision decision;
    const int64_t version = publish_generator(s, c, setup.model, log.str(), decision);
    if (version == 0) return false;
    f.set_version(version);
    f.set_published(true);
    set_gate(*f.mutable_gate(), decision);
    std::error_code ec;
    fs::remove(checkpoint_path, ec);                          // published: nothing left to resume
    fs::remove(fs::path(checkpoint_path).parent_path(), ec);  // only when empty
  }
  c.emit(std::move(e));
  return true;
}

}  // namespace motion::server
