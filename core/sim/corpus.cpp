#include "core/sim/corpus.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/io/atomic_file.h"
#include "core/mocap/dataset/dataset.h"
#include "core/mocap/formats/vicon_csv.h"
#include "core/parallel/thread_pool.h"
#include "core/random/random.h"
#include "core/sim/trial_simulator.h"

namespace motion::sim {
namespace {

constexpr uint64_t kTrialStream = 0x545249414cull;  // "TRIAL"
constexpr uint64_t kC7Stream = 0x4337ull;           // "C7"

// Runs body(i) for i in [0, n) on `threads` threads (items handed out in
// order); progress after each item, serialised. The first exception stops the
// remaining items and is rethrown.
void run_parallel(std::size_t n, int threads, const std::function<void(std::size_t)>& body,
                  const CorpusProgress& progress) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::size_t done = 0;
  std::exception_ptr error;
  auto worker = [&]() {
    for (;;) {
      if (failed.load()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed.store(true);
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (progress) progress(done, n);
    }
  };
  const int count = std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(n, 1))));
  std::vector<std::thread> pool;
  for (int k = 1; k < count; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

// Largest relative deviation of counts from targets, over targets >= min_count.
double count_error(const std::array<int, kStrategyCount>& counts, const StrategyVector& targets, double min_count) {
  double worst = 0;
  for (std::size_t s = 0; s < counts.size(); ++s)
    if (targets[s] >= min_count) worst = std::max(worst, std::abs(counts[s] - targets[s]) / targets[s]);
  return worst;
}

using FlowMatrix = Eigen::Matrix<double, kStrategyCount, kStrategyCount>;

// Trials with C7 performed as p and annotated as a, at (p, a): each trial planned once.
FlowMatrix annotation_flows(const CorpusPlan& plan) {
  FlowMatrix flow = FlowMatrix::Zero();
  const PlanOptions options = simulation_options(plan.config).plan;
  for (const TrialCondition& c : plan.trials) {
    if (c.c7_missing) continue;
    RandomStream rng(c.seed);
    const Strategy a = plan_trial(plan.participant_of(c), c, rng, options).annotated_strategy;
    flow(static_cast<int>(c.strategy), static_cast<int>(a)) += 1.0;
  }
  return flow;
}

std::array<int, kStrategyCount> annotated_counts_of(const FlowMatrix& flows) {
  std::array<int, kStrategyCount> counts{};
  for (int a = 0; a < kStrategyCount; ++a)
    counts[static_cast<std::size_t>(a)] = static_cast<int>(std::lround(flows.col(a).sum()));
  return counts;
}

// Performed counts x whose annotation gives `annotated`: with the annotation
// flows as shares F (F[p][a], the share of trials performed as p that are
// annotated as a), solves F^T x = annotated; at least 1 per strategy.
StrategyVector performed_targets(FlowMatrix flow, const StrategyVector& annotated) {
  for (int p = 0; p < kStrategyCount; ++p) {
    const double n = flow.row(p).sum();
    if (n > 0)
      flow.row(p) /= n;
    else
      flow(p, p) = 1.0;  // no trials yet: assume it is annotated as itself
  }
  Eigen::Matrix<double, kStrategyCount, 1> target;
  for (int s = 0; s < kStrategyCount; ++s) target(s) = annotated[static_cast<std::size_t>(s)];
  const Eigen::Matrix<double, kStrategyCount, 1> x = flow.transpose().colPivHouseholderQr().solve(target);
  StrategyVector out{};
  for (int s = 0; s < kStrategyCount; ++s) out[static_cast<std::size_t>(s)] = std::max(1.0, x(s));
  return out;
}

int thread_count(const SimulatorConfig& config) { return config.threads > 0 ? config.threads : num_threads(); }

std::size_t trial_count(const CorpusPlan& plan) {
  const std::size_t n = plan.trials.size(), limit = plan.config.trial_limit;
  return limit > 0 ? std::min(limit, n) : n;
}

// One scenes.csv row (corpus.h) of a trial's scene.
std::string scene_row(const std::string& id, const Scene& sc) {
  const Eigen::Vector2d u = (sc.bowl_start - sc.pivot).normalized(), d = sc.bowl_end - sc.bowl_start;
  const double values[] = {sc.bowl_start.x(), sc.bowl_start.y(), sc.bowl_end.x(),
                           sc.bowl_end.y(),   u.dot(d),          u.x() * d.y() - u.y() * d.x(),
                           sc.start_height,   sc.end_height,     sc.walk_m()};
  std::ostringstream row;
  row << id << std::fixed << std::setprecision(4);
  for (double v : values) row << ',' << v;
  return row.str() + "\n";
}

void write_scene_table(const std::string& dir, const CorpusPlan& plan) {
  std::string text =
      "trial_id,bowl_start_x_m,bowl_start_y_m,bowl_end_x_m,bowl_end_y_m,end_forward_m,end_left_m,"
      "start_table_height_m,end_table_height_m,walk_m\n";
  for (std::size_t i = 0; i < trial_count(plan); ++i)
    text += scene_row(plan.trial_id(i), plan_corpus_trial(plan, i).scene);
  write_file_atomically((std::filesystem::path(dir) / "scenes.csv").string(), text);
}

}  // namespace

uint64_t named_corpus_seed(const std::string& name) {
  if (name == "default") return kDefaultCorpusSeed;
  if (name == "validation-2" || name == "test") return kTestCorpusSeed;
  if (name == "sealed") return kSealedTestCorpusSeed;
  throw std::invalid_argument("unknown corpus '" + name + "' (default, validation-2 or test, sealed)");
}

void check_sealed_corpus(const SimulatorConfig& config) {
  if (config.seed != kSealedTestCorpusSeed) return;
  const char* release = std::getenv("MOTION_RELEASE_EVAL");
  if (!release || std::string(release) != "1") {
    throw std::invalid_argument("the sealed test corpus (seed " + std::to_string(kSealedTestCorpusSeed) +
                                ") is evaluated only by scripts/release-eval.sh");
  }
  if (config.scenes.mode != SceneMode::kVaried) {
    throw std::invalid_argument("the sealed test corpus has varied scenes (--scenes varied)");
  }
}

CorpusPlan plan_corpus(const SimulatorConfig& config) {
  check_sealed_corpus(config);
  if (config.participants < 1) throw std::invalid_argument("SimulatorConfig: participants must be >= 1");
  if (!(config.rate_hz > 0)) throw std::invalid_argument("SimulatorConfig: rate_hz must be positive");
  if (!(config.label_noise >= 0 && config.label_noise <= 1) ||
      !(config.ambiguous_label_rate >= 0 && config.ambiguous_label_rate <= 1))
    throw std::invalid_argument("SimulatorConfig: label_noise and ambiguous_label_rate must be in [0, 1]");
  CorpusPlan plan;
  plan.config = config;
  plan.participants = make_participants(config.seed, config.participants);
  plan.trials = study_design(config.participants);
  for (TrialCondition& c : plan.trials) {
    const auto within = static_cast<uint64_t>(&c - plan.trials.data()) % kTrialsPerParticipant;
    c.seed = derive_stream_seed(config.seed, kTrialStream, static_cast<uint64_t>(c.participant), within);
  }

  // The trials without C7: the study lost 53 of 858.
  const std::size_t n = plan.trials.size();
  const auto missing = static_cast<std::size_t>(
      config.missing_c7_trials >= 0 ? std::min<std::size_t>(static_cast<std::size_t>(config.missing_c7_trials), n)
                                    : static_cast<std::size_t>(std::llround(53.0 * static_cast<double>(n) / 858.0)));
  RandomStream rng(derive_stream_seed(config.seed, kC7Stream));
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  for (std::size_t i = 0; i < missing; ++i) {
    std::swap(order[i], order[i + rng.below(n - i)]);
    plan.trials[order[i]].c7_missing = true;
  }

  StrategyAssignment options;
  options.calibrate = config.match_study_strategy_counts;
  options.match_counts = config.match_study_strategy_counts;
  plan.strategies = assign_strategies(plan.trials, plan.participants, config.seed, config.strategy_model, options);
  FlowMatrix flows = annotation_flows(plan);
  plan.annotated_counts = annotated_counts_of(flows);
  // The study's counts are of annotated labels, and annotation moves
  // ambiguous trials between strategies: draw the performed strategies so
  // that the annotated ones land on the study's counts.
  // Up to six rounds, each re-estimating the flows; the round whose
  // annotated counts come nearest the study's is kept.
  if (config.match_study_strategy_counts) {
    const StrategyVector study = plan.strategies.targets;
    CorpusPlan best = plan;
    double best_error = count_error(plan.annotated_counts, study, options.min_count);
    options.tolerance = 0.05;
    for (int round = 0; round < 6 && best_error > 0.08; ++round) {
      options.targets = performed_targets(flows, study);
      plan.strategies = assign_strategies(plan.trials, plan.participants, config.seed, config.strategy_model, options);
      flows = annotation_flows(plan);
      plan.annotated_counts = annotated_counts_of(flows);
      const double error = count_error(plan.annotated_counts, study, options.min_count);
      if (error < best_error) {
        best_error = error;
        best = plan;
      }
    }
    plan = std::move(best);
  }
  return plan;
}

SimulationOptions simulation_options(const SimulatorConfig& config) {
  SimulationOptions options;
  options.noise_m = config.noise_m;
  PlanOptions& p = options.plan;
  p.rate_hz = config.rate_hz;
  p.gap_trial_fraction = config.gap_trial_fraction;
  p.long_gap_trial_fraction = config.long_gap_trial_fraction;
  p.glitch_trial_fraction = config.glitch_trial_fraction;
  p.cues = config.cues;
  p.label_noise = config.label_noise;
  p.ambiguous_label_rate = config.ambiguous_label_rate;
  p.scenes = config.scenes;
  options.tracker = config.tracker;
  return options;
}

std::array<int, kStrategyCount> annotated_strategy_counts(const CorpusPlan& plan) {
  return annotated_counts_of(annotation_flows(plan));
}

TrialPlan plan_corpus_trial(const CorpusPlan& plan, std::size_t i) {
  const TrialCondition& c = plan.trials.at(i);
  RandomStream rng(c.seed);
  return plan_trial(plan.participant_of(c), c, rng, simulation_options(plan.config).plan);
}

Trial simulate_corpus_trial(const CorpusPlan& plan, std::size_t i) {
  const TrialCondition& c = plan.trials.at(i);
  RandomStream rng(c.seed);
  return simulate_trial(plan.participant_of(c), c, rng, simulation_options(plan.config));
}

std::vector<SimulatedTrial> simulate_corpus(const SimulatorConfig& config, const CorpusProgress& progress) {
  const CorpusPlan plan = plan_corpus(config);
  std::vector<SimulatedTrial> out(trial_count(plan));
  run_parallel(
      out.size(), thread_count(config),
      [&](std::size_t i) {
        out[i].condition = plan.trials[i];
        out[i].trial = simulate_corpus_trial(plan, i);
      },
      progress);
  return out;
}

void write_corpus(const std::string& dir, const SimulatorConfig& config, const CorpusProgress& progress) {
  const CorpusPlan plan = plan_corpus(config);
  std::filesystem::create_directories(dir);
  std::vector<DatasetEntry> entries(trial_count(plan));
  run_parallel(
      entries.size(), thread_count(config),
      [&](std::size_t i) {
        const TrialCondition& c = plan.trials[i];
        const Participant& p = plan.participant_of(c);
        const Trial trial = simulate_corpus_trial(plan, i);
        DatasetEntry& e = entries[i];
        e.trial_id = trial.id;
        e.labels = trial.labels;
        e.file = trial.id + ".csv";
        ViconCsvWriteOptions options;
        options.subject = p.id;
        options.millimetres = true;
        options.decimals = config.csv_decimals;
        write_vicon_csv_file((std::filesystem::path(dir) / e.file).string(), trial, options);
      },
      progress);
  write_manifest(dir, entries);
  if (config.scenes.mode == SceneMode::kVaried) write_scene_table(dir, plan);
}

}  // namespace motion::sim
