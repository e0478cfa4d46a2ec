#include "server/train_job.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <sstream>

#include <spdlog/spdlog.h>

#include "core/classify/promotion_gate.h"
#include "core/io/model_repository.h"
#include "core/io/utc_time.h"
#include "core/mocap/dataset/dataset.h"
#include "core/mocap/format_error.h"
#include "core/parallel/thread_pool.h"
#include "server/client_text.h"
#include "server/request_error.h"
#include "server/train_events.h"

namespace motion::server {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kChunk = 16;  // trials between stop checks in the data phase

RequestError permission_denied(const std::string& m) { return RequestError(grpc::StatusCode::PERMISSION_DENIED, m); }

std::string resolve_dataset(const std::string& relative, const std::string& data_root) {
  if (data_root.empty()) {
    throw RequestError(grpc::StatusCode::FAILED_PRECONDITION,
                       "dataset: the server has no --data-root; only the simulated corpus can be used");
  }
  if (relative.empty()) throw invalid_argument("dataset: empty path (a folder relative to the data root)");
  const fs::path rel(relative);
  if (rel.is_absolute()) {
    throw permission_denied("dataset: '" + client_text(relative) +
                            "' is absolute; give a folder relative to the data root");
  }
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(data_root, ec);
  const fs::path target = fs::weakly_canonical(root / rel, ec);
  auto r = root.begin();
  auto t = target.begin();
  for (; r != root.end() && t != target.end(); ++r, ++t)
    if (*r != *t) break;
  if (r != root.end() || ec)
    throw permission_denied("dataset: '" + client_text(relative) + "' is outside the data root");
  if (!fs::is_directory(target, ec)) {
    throw RequestError(grpc::StatusCode::NOT_FOUND,
                       "dataset: '" + client_text(relative) + "' is not a folder under the data root");
  }
  return target.string();
}

// Publishes `model` as the next version through the promotion gate. The
// reference corpus is simulated before the registry's publish lock is taken;
// the comparison and the publish run under it. Returns the published version
// (0 when stopped first) and sets `decision`.
int64_t publish_gated(const TrainPlan& plan, const std::string& job_id, const std::string& model_root,
                      ModelRegistry& models, const ClassifierModel& model, const std::string& log, std::stop_token stop,
                      PromotionDecision& decision) {
  const std::string dir = (fs::path(model_root) / plan.model_name).string();
  std::vector<Trial> reference;
  if (const std::optional<ReferenceSet> set = read_reference_set(dir)) reference = reference_trials(*set, stop);
  int64_t published = 0;
  models.publish(plan.model_name, [&](std::shared_ptr<const ServedClassifier> serving) -> int64_t {
    if (stop.stop_requested()) return 0;
    GateInput input{dir,          &model,    serving ? serving->model.get() : nullptr, serving ? serving->version : 0,
                    std::nullopt, plan.force};
    if (plan.simulated) input.training_corpus_seed = plan.corpus.seed;
    decision = decide_promotion(input, reference);
    published = publish_with_decision(dir, model.to_checkpoint(), {{"training.log", log}}, decision);
    return published;
  });
  if (decision.forced) {
    spdlog::warn("train job={} model={} version={} published as serving by force: {}", job_id, plan.model_name,
                 published, decision.reason);
  } else {
    spdlog::info("train job={} model={} version={} promotion gate: {}", job_id, plan.model_name, published,
                 decision.reason);
  }
  return published;
}

// The classifier's task and hyperparameters.
void plan_classifier(const v1::TrainRequest& request, TrainPlan& plan) {
  try {
    plan.task = parse_task(request.target());
  } catch (const std::invalid_argument&) {
    throw invalid_argument("target: unknown target '" + client_text(request.target()) +
                           "' (weight, balance, strategy or generator)");
  }
  plan.model_name = "classifier-" + to_string(plan.task);
  plan.run.task = plan.task;

  const v1::ClassifierHyperparameters& h = request.classifier();
  const uint32_t epochs = h.epochs() == 0 ? 100 : h.epochs();
  if (epochs > 10000) throw invalid_argument("classifier.epochs: " + std::to_string(epochs) + " exceeds 10000");
  const uint32_t batch = h.batch_size() == 0 ? 64 : h.batch_size();
  if (batch > 4096) throw invalid_argument("classifier.batch_size: " + std::to_string(batch) + " exceeds 4096");
  const double lr = h.learning_rate() == 0 ? 1e-3 : h.learning_rate();
  if (!std::isfinite(lr) || lr <= 0 || lr > 1) {
    throw invalid_argument("classifier.learning_rate: must be in (0, 1] (got " + number_text(lr) + ")");
  }
  if (h.augmentation_factor() > 64) {
    throw invalid_argument("classifier.augmentation_factor: " + std::to_string(h.augmentation_factor()) +
                           " exceeds 64");
  }
  if (!std::isfinite(h.dropout()) || h.dropout() < 0 || h.dropout() > 0.95) {
    throw invalid_argument("classifier.dropout: must be in [0, 0.95] (got " + number_text(h.dropout()) + ")");
  }
  if (h.patience() > 10000) throw invalid_argument("classifier.patience: exceeds 10000");
  const uint64_t seed = h.seed() == 0 ? 1 : h.seed();
  plan.run.split_seed = seed;
  plan.run.augmentation_seed = seed + 1;
  plan.run.init_seed = seed + 2;
  plan.run.training.seed = seed + 3;
  plan.run.training.epochs = static_cast<int>(epochs);
  plan.run.training.batch_size = batch;
  plan.run.training.learning_rate = lr;
  plan.run.training.patience = static_cast<int>(h.patience());
  plan.run.dropout = static_cast<float>(h.dropout());
  plan.run.augment = h.augmentation_factor() > 0;
  if (plan.run.augment) plan.run.augmentation.copies = static_cast<int>(h.augmentation_factor());
  try {
    plan.run.architecture = parse_classifier_architecture(h.architecture().empty() ? "hierarchical" : h.architecture());
  } catch (const std::invalid_argument& e) {
    throw invalid_argument(std::string("classifier.architecture: ") + e.what());
  }
  if (h.split().empty() || h.split() == "study") {
    plan.run.split = SplitKind::kStudyRandom;
  } else if (h.split() == "participants") {
    plan.run.split = SplitKind::kLeaveParticipantsOut;
    // Checked against the corpus's participants once they are known; bounded here before any arithmetic.
    constexpr uint32_t kMaxHeldOut = 10000;
    if (h.held_out_participants() > kMaxHeldOut) {
      throw invalid_argument("classifier.held_out_participants: " + std::to_string(h.held_out_participants()) +
                             " exceeds " + std::to_string(kMaxHeldOut) + " (and must be fewer than the participants)");
    }
    plan.run.held_out_participants = h.held_out_participants() == 0 ? 3 : static_cast<int>(h.held_out_participants());
  } else {
    throw invalid_argument("classifier.split: unknown split '" + client_text(h.split()) + "' (study, participants)");
  }

  plan.epochs = plan.run.training.epochs;
}

// The data source: a dataset under the data root or the simulated corpus.
void plan_data(const v1::TrainRequest& request, const std::string& data_root, TrainPlan& plan) {
  if (request.data_case() == v1::TrainRequest::kDataset) {
    plan.simulated = false;
    plan.dataset_dir = resolve_dataset(request.dataset(), data_root);
    plan.data_root = data_root;
    plan.describe = "dataset " + client_text(request.dataset());
  } else {
    const v1::SimulatedCorpus& s = request.simulated();
    if (s.participants() > 13) {
      throw invalid_argument("simulated.participants: " + std::to_string(s.participants()) + " exceeds 13");
    }
    plan.corpus.seed = s.seed() == 0 ? plan.corpus.seed : s.seed();
    plan.corpus.participants = s.participants() == 0 ? 13 : static_cast<int>(s.participants());
    if (!plan.generator && plan.run.split == SplitKind::kLeaveParticipantsOut &&
        plan.run.held_out_participants >= plan.corpus.participants) {
      throw invalid_argument("classifier.held_out_participants: " + std::to_string(plan.run.held_out_participants) +
                             " must be fewer than the corpus's " + std::to_string(plan.corpus.participants) +
                             " participants");
    }
    if (plan.generator && plan.generator->run.held_out_participants >= plan.corpus.participants) {
      throw invalid_argument(
          "generator.held_out_participants: " + std::to_string(plan.generator->run.held_out_participants) +
          " must be fewer than the corpus's " + std::to_string(plan.corpus.participants) + " participants");
    }
    plan.describe = "simulated corpus seed " + std::to_string(plan.corpus.seed) + " (" +
                    std::to_string(plan.corpus.participants) + " participants)";
  }
}

}  // namespace

TrainPlan plan_training(const v1::TrainRequest& request, const std::string& data_root, const std::string& model_root) {
  TrainPlan plan;
  if (request.target() == "generator") {
    plan.generator = plan_generator_training(request.generator(), model_root);
    plan.model_name = plan.generator->model_name;
    plan.epochs = plan.generator->run.training.epochs;
  } else {
    plan_classifier(request, plan);
  }
  plan_data(request, data_root, plan);
  plan.publish = request.publish();
  plan.force = request.force();
  return plan;
}

namespace {

using DataProgress = std::function<void(std::size_t done, std::size_t total)>;

// The plan's trials (simulated in parallel, or read from the dataset): the
// first half of the data phase. False when stopped.
bool load_trials(const TrainPlan& plan, const DataProgress& data_progress, std::stop_token stop,
                 std::vector<Trial>& trials) {
  if (plan.simulated) {
    const sim::CorpusPlan corpus = sim::plan_corpus(plan.corpus);
    const std::size_t n = corpus.trials.size();
    trials.resize(n);
    for (std::size_t begin = 0; begin < n; begin += kChunk) {
      if (stop.stop_requested()) return false;
      const std::size_t end = std::min(n, begin + kChunk);
      parallel_for(static_cast<int64_t>(end - begin), 1, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) {
          const std::size_t k = begin + static_cast<std::size_t>(i);
          trials[k] = sim::simulate_corpus_trial(corpus, k);
        }
      });
      data_progress(end, 2 * n);
    }
    return true;
  }
  const Dataset dataset = Dataset::open(plan.dataset_dir, plan.data_root);
  for (std::size_t i = 0; i < dataset.size(); ++i) {
    if (stop.stop_requested()) return false;
    trials.push_back(dataset.load(i));
    if ((i + 1) % kChunk == 0 || i + 1 == dataset.size()) data_progress(i + 1, 2 * dataset.size());
  }
  return true;
}

// The classification preprocessing of `trials` in chunks: the second half of the data phase.
std::optional<PreparedCorpus> prepare_for_classifier(std::vector<Trial>& trials, const DataProgress& data_progress,
                                                     std::stop_token stop) {
  PreparedCorpus corpus;
  const ClassificationPreprocessing preprocessing;
  for (std::size_t begin = 0; begin < trials.size(); begin += 4 * kChunk) {
    if (stop.stop_requested()) return std::nullopt;
    const std::size_t end = std::min(trials.size(), begin + 4 * kChunk);
    const std::vector<Trial> chunk(trials.begin() + static_cast<std::ptrdiff_t>(begin),
                                   trials.begin() + static_cast<std::ptrdiff_t>(end));
    PreparedCorpus part = prepare_corpus(chunk, preprocessing);
    for (auto& t : part.trials) corpus.trials.push_back(std::move(t));
    for (auto& r : part.rejected) corpus.rejected.push_back(std::move(r));
    data_progress(trials.size() + end, 2 * trials.size());
  }
  trials.clear();
  trials.shrink_to_fit();
  return corpus;
}

// Trains, and publishes through the promotion gate when asked. False when stopped.
bool train_classifier_job(const TrainPlan& plan, std::vector<Trial>& trials, const TrainJobContext& c,
                          const DataProgress& data_progress) {
  const std::optional<PreparedCorpus> corpus = prepare_for_classifier(trials, data_progress, c.stop);
  if (!corpus) return false;
  c.emit(started_event(c.job_id, plan.model_name, corpus->trials.size(), corpus->rejected.size()));
  if (c.stop.stop_requested()) return false;

  std::ostringstream log;
  log << "# motiond Train job " << c.job_id << ", " << now_utc() << "\n# corpus: " << plan.describe << ", "
      << corpus->trials.size() << " usable trials, " << corpus->rejected.size() << " rejected\n";
  log << "epoch,train_loss,train_accuracy,val_loss,val_accuracy,elapsed_s\n";
  const TrainingCallback on_epoch = [&](const TrainingProgress& p) {
    c.emit(epoch_progress_event(p));
    c.progress_ratio(0.2 + 0.8 * (p.epochs ? static_cast<double>(p.epoch) / p.epochs : 1.0));
    const auto metric = [&](const char* k) { return p.metrics.count(k) ? p.metrics.at(k) : 0.0; };
    log << p.epoch << "," << metric("train_loss") << "," << metric("train_accuracy") << "," << metric("val_loss") << ","
        << metric("val_accuracy") << "," << p.elapsed_s << "\n";
    if (p.improved) {
      v1::TrainEvent e;
      e.mutable_checkpoint()->set_epoch(static_cast<uint32_t>(p.epoch));
      put_metrics(*e.mutable_checkpoint()->mutable_metrics(), p.metrics);
      c.emit(std::move(e));
    }
  };
  ClassifierRunResult r = run_classifier(*corpus, plan.run, on_epoch, c.stop);
  if (c.stop.stop_requested() || r.training.stopped) return false;

  r.model.provenance["corpus"] = plan.describe;
  r.model.provenance["trained_at"] = now_utc();
  r.model.provenance["trained_by"] = "motiond Train " + c.job_id;
  r.model.provenance["rejected_trials"] = std::to_string(corpus->rejected.size());
  v1::TrainEvent e;
  auto* f = e.mutable_finished();
  f->set_model_name(plan.model_name);
  (*f->mutable_metrics())["validation_accuracy"] = r.validation.accuracy;
  (*f->mutable_metrics())["best_epoch"] = r.training.best_epoch;
  (*f->mutable_metrics())["epochs_run"] = r.training.epochs_run;
  (*f->mutable_metrics())["train_trials"] = static_cast<double>(r.train_trials);
  (*f->mutable_metrics())["validation_trials"] = static_cast<double>(r.validation_trials);
  if (plan.publish) {
    PromotionDecision d;
    const int64_t version = publish_gated(plan, c.job_id, c.model_root, *c.models, r.model, log.str(), c.stop, d);
    if (version == 0) return false;
    f->set_version(version);
    f->set_published(true);
    set_gate(*f->mutable_gate(), d);
  }
  c.emit(std::move(e));
  return true;
}

}  // namespace

TrainJobResult run_training(const TrainPlan& plan, const std::string& job_id, const std::string& model_root,
                            ModelRegistry& models, const std::function<void(v1::TrainEvent)>& emit,
                            const std::function<void(double)>& progress_ratio, std::stop_token stop) {
  TrainJobResult result;
  const auto t0 = std::chrono::steady_clock::now();
  const DataProgress data_progress = [&](std::size_t done, std::size_t total) {
    v1::TrainEvent e;
    auto* p = e.mutable_progress();
    p->set_phase("data");
    const double ratio = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    p->set_ratio(ratio);
    p->set_elapsed_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    emit(std::move(e));  // p points into e: not used after the move
    progress_ratio(0.2 * ratio);
  };
  const TrainJobContext context{job_id, model_root, &models, emit, progress_ratio, stop};
  try {
    std::vector<Trial> trials;
    bool completed = load_trials(plan, data_progress, stop, trials);
    if (completed && plan.generator) {
      completed = train_generator_job({*plan.generator, plan.describe, plan.publish, plan.force}, trials, context);
    } else if (completed) {
      completed = train_classifier_job(plan, trials, context, data_progress);
    }
    result.outcome = completed ? TrainOutcome::kFinished : TrainOutcome::kCancelled;
    if (completed) progress_ratio(1.0);
    return result;
  } catch (const MocapFormatError& e) {
    result.reason = e.what();
    result.precondition = true;
  } catch (const std::invalid_argument& e) {
    result.reason = e.what();
    result.precondition = true;
  } catch (const std::exception& e) {
    result.reason = e.what();
  }
  result.outcome = TrainOutcome::kFailed;
  v1::TrainEvent e;
  e.mutable_failed()->set_reason(result.reason);
  emit(std::move(e));
  return result;
}

}  // namespace motion::server
