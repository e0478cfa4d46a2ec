// motion-lab train classifier / eval classifier.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/classify/classifier_run.h"
#include "core/io/atomic_file.h"
#include "core/io/model_repository.h"
#include "core/parallel/thread_pool.h"
#include "tools/motion_lab/commands.h"
#include "tools/motion_lab/corpus_source.h"
#include "tools/motion_lab/interrupt.h"
#include "tools/motion_lab/progress_bar.h"
#include "tools/motion_lab/publish_target.h"
#include "tools/motion_lab/run_log.h"

namespace motion::lab {
namespace {

using json = nlohmann::ordered_json;

struct ClassifierCommandOptions {
  CorpusSource source;
  std::string task = "weight";
  std::string architecture = "hierarchical";
  std::string split = "study";
  int held_out = 3;
  std::string augment = "all";  // none | rotation | translation | scaling | all
  int augment_factor = 10;
  int epochs = 400;
  int64_t batch = 64;
  double learning_rate = 1e-3;
  float dropout = 0.5f;
  uint64_t seed = 1;
  int patience = 0;
  int threads = 0;

  void add_options(CLI::App& cmd) {
    source.add_options(cmd);
    cmd.add_option("--task", task, "weight | balance | strategy")
        ->check(CLI::IsMember({"weight", "balance", "strategy"}))
        ->capture_default_str();
    cmd.add_option("--arch", architecture, "hierarchical (the study's CNN) | lstm (the baseline)")
        ->check(CLI::IsMember({"hierarchical", "lstm"}))
        ->capture_default_str();
    cmd.add_option("--split", split, "study (random validation split 50/100/100) | lpo (leave participants out)")
        ->check(CLI::IsMember({"study", "lpo"}))
        ->capture_default_str();
    cmd.add_option("--held-out", held_out, "participants held out with --split lpo")
        ->check(CLI::Range(1, 100))
        ->capture_default_str();
    cmd.add_option("--augment", augment, "none | rotation | translation | scaling | all")
        ->check(CLI::IsMember({"none", "rotation", "translation", "scaling", "all"}))
        ->capture_default_str();
    cmd.add_option("--augment-factor", augment_factor, "copies per training trial (the original is one)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    cmd.add_option("--epochs", epochs, "maximum epochs (the best validation epoch is kept)")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    cmd.add_option("--batch", batch, "mini-batch size")->check(CLI::Range(1, 65536))->capture_default_str();
    cmd.add_option("--lr", learning_rate, "Adam learning rate")->check(CLI::PositiveNumber)->capture_default_str();
    cmd.add_option("--dropout", dropout, "dropout before the last dense layer")
        ->check(CLI::Range(0.0, 0.95))
        ->capture_default_str();
    cmd.add_option("--seed", seed, "seed of the split, augmentation, initialisation and shuffling")
        ->capture_default_str();
    cmd.add_option("--patience", patience, "stop after N epochs without improvement (0: never)")
        ->check(CLI::Range(0, 100000));
    cmd.add_option("--threads", threads, "worker threads (0: all cores)")->check(CLI::Range(0, 256));
  }

  ClassifierRunOptions run_options(uint64_t run_seed) const {
    ClassifierRunOptions o;
    o.task = parse_task(task);
    o.architecture = parse_classifier_architecture(architecture);
    o.split = split == "lpo" ? SplitKind::kLeaveParticipantsOut : SplitKind::kStudyRandom;
    o.held_out_participants = held_out;
    o.split_seed = run_seed;
    o.augmentation_seed = run_seed + 1;
    o.init_seed = run_seed + 2;
    o.training.seed = run_seed + 3;
    o.augment = augment != "none";
    o.augmentation.copies = augment_factor;
    o.augmentation.rotate = augment == "all" || augment == "rotation";
    o.augmentation.translate = augment == "all" || augment == "translation";
    o.augmentation.scale = augment == "all" || augment == "scaling";
    o.dropout = dropout;
    o.training.epochs = epochs;
    o.training.batch_size = batch;
    o.training.learning_rate = learning_rate;
    o.training.patience = patience;
    return o;
  }
};

PreparedCorpus prepare(const std::vector<Trial>& trials, const ClassificationPreprocessing& preprocessing) {
  ProgressBar bar("preprocess");
  PreparedCorpus corpus =
      prepare_corpus(trials, preprocessing, [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
  bar.finish(std::to_string(corpus.trials.size()) + " usable, " + std::to_string(corpus.rejected.size()) + " rejected");
  return corpus;
}

json metrics_json(const ClassificationMetrics& m, const std::vector<std::string>& classes) {
  json out;
  out["classes"] = classes;
  out["n"] = m.n;
  out["accuracy"] = m.accuracy;
  json recall = json::object();
  for (std::size_t c = 0; c < classes.size(); ++c) {
    recall[classes[c]] = std::isnan(m.recall[c]) ? json(nullptr) : json(m.recall[c]);
  }
  out["recall"] = recall;
  out["confusion"] = m.confusion;
  return out;
}

TrainingCallback epoch_progress(ProgressBar& bar) {
  return [&bar](const TrainingProgress& p) {
    char extra[160];
    std::snprintf(extra, sizeof extra, "loss %.4f  acc %.3f  val %.3f%s", p.metrics.at("train_loss"),
                  p.metrics.at("train_accuracy"), p.metrics.count("val_accuracy") ? p.metrics.at("val_accuracy") : 0.0,
                  p.improved ? " *" : "");
    bar.update(static_cast<std::size_t>(p.epoch), static_cast<std::size_t>(p.epochs), extra);
  };
}

// The training log of a run: the command, the corpus, one row per epoch and the validation summary.
std::string classifier_training_log(const CLI::App& command, const ClassifierCommandOptions& options,
                                    const PreparedCorpus& corpus, const ClassifierRunResult& r, const json& summary) {
  std::ostringstream log;
  log << run_log_header("train classifier", command);
  log << "\n# corpus: " << options.source.describe() << ", " << corpus.trials.size() << " usable trials, "
      << corpus.rejected.size() << " rejected\n";
  log << "epoch,train_loss,train_accuracy,val_loss,val_accuracy,elapsed_s\n";
  for (const auto& p : r.training.history) {
    log << p.epoch << "," << p.metrics.at("train_loss") << "," << p.metrics.at("train_accuracy") << ","
        << (p.metrics.count("val_loss") ? p.metrics.at("val_loss") : 0.0) << ","
        << (p.metrics.count("val_accuracy") ? p.metrics.at("val_accuracy") : 0.0) << "," << p.elapsed_s << "\n";
  }
  log << "# validation: " << summary.dump() << "\n";
  return log.str();
}

// motion-lab train classifier: trains, then publishes (through the gate) or writes the checkpoint.
void train_classifier(const ClassifierCommandOptions& options, const PublishTarget& out, const CLI::App& command) {
  if (options.threads > 0) set_num_threads(options.threads);
  const std::vector<Trial> trials = options.source.load();
  const PreparedCorpus corpus = prepare(trials, ClassificationPreprocessing{});
  ProgressBar bar("train " + options.task);
  const StopOnInterrupt interrupt;  // Ctrl-C: stop after this step, keep the best epoch so far
  ClassifierRunResult r =
      run_classifier(corpus, options.run_options(options.seed), epoch_progress(bar), interrupt.token());
  bar.finish("best epoch " + std::to_string(r.training.best_epoch) + ", validation accuracy " +
             std::to_string(r.validation.accuracy));
  r.model.preprocessing.point_set = options.source.simulation.tracker.point_set;  // the trials' virtual markers
  r.model.provenance["corpus"] = options.source.describe();
  r.model.provenance["seed"] = std::to_string(options.seed);
  r.model.provenance["epochs"] = std::to_string(options.epochs);
  r.model.provenance["trained_at"] = now_utc();
  r.model.provenance["rejected_trials"] = std::to_string(corpus.rejected.size());
  if (interrupt.interrupted()) {
    r.model.provenance["stopped"] = "interrupted after " + std::to_string(r.training.history.size()) + " of " +
                                    std::to_string(options.epochs) + " epochs";
  }
  json summary = metrics_json(r.validation, r.model.classes());
  summary["best_epoch"] = r.training.best_epoch;
  summary["train_trials"] = r.train_trials;
  summary["train_samples"] = r.train_samples;
  const std::string log = classifier_training_log(command, options, corpus, r, summary);
  std::optional<uint64_t> corpus_seed;
  if (options.source.data_dir.empty()) corpus_seed = options.source.simulation.seed;
  const bool publishes = !out.is_file() && (!interrupt.interrupted() || out.publish_interrupted);
  const PromotionDecision decision = publishes ? out.classifier_decision(r.model, corpus_seed) : PromotionDecision{};
  const json written = out.write(r.model.to_checkpoint(), {{"training.log", log}}, decision,
                                 interrupt.interrupted());  // named: items() must not outlive it
  for (const auto& [k, v] : written.items()) summary[k] = v;
  std::cout << summary.dump() << "\n";
}

// motion-lab eval classifier --model: a trained model's metrics on the trials of its task.
// One line per evaluated trial: its id, true class and predicted class (the same trials of two point sets
// are found by id).
void write_trial_predictions(const std::string& path, const std::vector<const PreparedTrial*>& subset,
                             const LabelledSequences& data, const std::vector<int64_t>& predicted,
                             const std::vector<std::string>& classes) {
  if (static_cast<std::size_t>(data.size()) != subset.size()) {
    throw std::logic_error("eval classifier: labels and trials differ in number");
  }
  std::string csv = "id,truth,predicted\n";
  for (std::size_t i = 0; i < subset.size(); ++i) {
    csv += subset[i]->id + "," + classes[static_cast<std::size_t>(data.labels[i])] + "," +
           classes[static_cast<std::size_t>(predicted[i])] + "\n";
  }
  write_file_atomically(path, csv);
}

void evaluate_classifier_model(const ClassifierCommandOptions& options, const std::vector<Trial>& trials,
                               const std::string& model_path, bool as_json, const std::string& trials_out) {
  const std::string path = resolve_model_path(model_path);
  const ClassifierModel model = ClassifierModel::load(path);
  const PreparedCorpus corpus = prepare(trials, model.preprocessing);
  std::vector<const PreparedTrial*> subset;
  for (const auto& t : corpus.trials)
    if (task_class_index(model.task(), t.labels) >= 0) subset.push_back(&t);
  const LabelledSequences data = labelled_sequences(subset, model.task(), model.normalization);
  std::vector<int64_t> predicted;
  if (data.size() > 0) {
    for (const auto& p : model.probabilities_normalized(data.x)) {
      predicted.push_back(std::max_element(p.begin(), p.end()) - p.begin());
    }
  }
  const ClassificationMetrics m =
      classification_metrics(data.labels, predicted, static_cast<int64_t>(model.classes().size()));
  json out;
  out["task"] = to_string(model.task());
  out["model"] = path;
  out["data"] = options.source.describe();
  const json metrics = metrics_json(m, model.classes());  // a named object: items() must not outlive it
  for (const auto& [k, v] : metrics.items()) out[k] = v;
  out["rejected_trials"] = corpus.rejected.size();
  if (!trials_out.empty()) write_trial_predictions(trials_out, subset, data, predicted, model.classes());
  std::cout << (as_json ? out.dump() : out.dump(2)) << "\n";
}

// motion-lab eval classifier without --model: `seeds` training runs of the
// configured experiment, their validation metrics' mean and spread.
void run_classifier_experiment(const ClassifierCommandOptions& options, const std::vector<Trial>& trials, int seeds,
                               bool as_json) {
  const PreparedCorpus corpus = prepare(trials, ClassificationPreprocessing{});
  std::vector<double> accuracies;
  json runs = json::array();
  std::vector<std::string> classes;
  std::vector<std::vector<int64_t>> confusion_sum;
  for (int s = 0; s < seeds; ++s) {
    const uint64_t run_seed = options.seed + static_cast<uint64_t>(s) * 1000;
    ProgressBar bar("run " + std::to_string(s + 1) + "/" + std::to_string(seeds));
    const ClassifierRunResult r = run_classifier(corpus, options.run_options(run_seed), epoch_progress(bar));
    bar.finish("validation accuracy " + std::to_string(r.validation.accuracy));
    accuracies.push_back(r.validation.accuracy);
    classes = r.model.classes();
    if (confusion_sum.empty())
      confusion_sum = r.validation.confusion;
    else
      for (std::size_t i = 0; i < confusion_sum.size(); ++i)
        for (std::size_t j = 0; j < confusion_sum.size(); ++j) confusion_sum[i][j] += r.validation.confusion[i][j];
    json run = metrics_json(r.validation, classes);
    run["seed"] = run_seed;
    run["best_epoch"] = r.training.best_epoch;
    run["train_samples"] = r.train_samples;
    if (!r.held_out.empty()) run["held_out"] = r.held_out;
    runs.push_back(run);
  }
  const MeanAndSpread a = mean_and_spread(accuracies);
  json out;
  out["task"] = options.task;
  out["arch"] = options.architecture;
  out["split"] = options.split;
  out["augment"] = options.augment == "none" ? "none" : options.augment + " x" + std::to_string(options.augment_factor);
  out["epochs"] = options.epochs;
  out["data"] = options.source.describe();
  out["usable_trials"] = corpus.trials.size();
  out["classes"] = classes;
  out["accuracy_mean"] = a.mean;
  out["accuracy_std"] = a.stddev;
  out["accuracy_min"] = a.min;
  out["accuracy_max"] = a.max;
  out["confusion_sum"] = confusion_sum;
  out["runs"] = runs;
  std::cout << (as_json ? out.dump() : out.dump(2)) << "\n";
}

}  // namespace

void add_classifier_commands(CLI::App& train, CLI::App& eval) {
  // ---- motion-lab train classifier
  auto options = std::make_shared<ClassifierCommandOptions>();
  auto out = std::make_shared<PublishTarget>();
  CLI::App* train_cmd = train.add_subcommand("classifier", "train a weight, balance or strategy classifier");
  options->add_options(*train_cmd);
  train_cmd
      ->add_option("--out", out->out,
                   "a model folder (publishes the next version N/model.ckpt, through the promotion gate when the "
                   "folder serves a version) or a .ckpt file")
      ->required();
  out->add_options(*train_cmd, true);
  train_cmd->callback([options, out, train_cmd] { train_classifier(*options, *out, *train_cmd); });

  // ---- motion-lab eval classifier
  auto eval_options = std::make_shared<ClassifierCommandOptions>();
  auto model_path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  auto seeds = std::make_shared<int>(3);
  auto trials_out = std::make_shared<std::string>();
  CLI::App* eval_cmd = eval.add_subcommand(
      "classifier",
      "with --model: accuracy, recall and confusion of a trained model on --data; without: train --seeds runs of "
      "the configured experiment and report the validation metrics' mean and spread");
  eval_options->add_options(*eval_cmd);
  eval_cmd->add_option("--model", *model_path,
                       "a checkpoint file or a model folder (the version motiond serves from it by default)");
  eval_cmd->add_option("--seeds", *seeds, "training runs (experiment mode)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  eval_cmd->add_flag("--json", *as_json, "print one JSON object");
  eval_cmd->add_option("--trials-out", *trials_out, "with --model: write each trial's id, truth and prediction (CSV)");
  eval_cmd->callback([eval_options, model_path, as_json, seeds, trials_out] {
    if (eval_options->threads > 0) set_num_threads(eval_options->threads);
    const std::vector<Trial> trials = eval_options->source.load();
    if (!model_path->empty()) {
      evaluate_classifier_model(*eval_options, trials, *model_path, *as_json, *trials_out);
    } else {
      run_classifier_experiment(*eval_options, trials, *seeds, *as_json);
    }
  });
}

}  // namespace motion::lab
