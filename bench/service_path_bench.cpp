// The per-request work motiond does outside gRPC, on the engine alone:
// preparing one raw trial for classification (marker mapping, gap filling,
// motion window, sampling) and classifying it with three models.
// docs/benchmarks.md ("Service path") has the measured numbers.
//
//   build/release/bench/motion_bench --benchmark_filter='RawTrial'
#include <benchmark/benchmark.h>

#include "core/classify/classification_preprocessing.h"
#include "core/classify/classifier_model.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

// A 10 s carry at 119.88 Hz: 1,199 frames, the size of a study trial.
Trial study_sized_trial() {
  SyntheticCarryOptions o;
  o.rate_hz = 119.88;
  o.duration_s = 10.0;
  o.move_start_s = 3.0;
  o.move_end_s = 6.5;
  return make_synthetic_carry(o);
}

void BM_PrepareRawTrial(benchmark::State& state) {
  set_num_threads(1);
  const Trial trial = study_sized_trial();
  const ClassificationPreprocessing preprocessing;
  for (auto _ : state) {
    PreparedSequence p = prepare_for_classification(trial, preprocessing);
    benchmark::DoNotOptimize(p.features.data());
  }
  state.counters["frames"] = static_cast<double>(trial.frames);
}
BENCHMARK(BM_PrepareRawTrial)->Unit(benchmark::kMicrosecond);

void BM_ClassifyRawTrialThreeTasks(benchmark::State& state) {
  set_num_threads(1);
  const Trial trial = study_sized_trial();
  std::vector<ClassifierModel> models;
  for (Task task : {Task::kWeight, Task::kBalance, Task::kStrategy}) {
    ClassifierModel m(task, ClassifierArchitecture::kHierarchical, 1);
    const PreparedSequence p = prepare_for_classification(trial, m.preprocessing);
    m.normalization = FeatureNormalization::fit({p.features, p.features * 1.01f});
    models.push_back(std::move(m));
  }
  for (auto _ : state) {
    const PreparedSequence p = prepare_for_classification(trial, models.front().preprocessing);
    for (const auto& m : models) {
      Classification c = m.classify_features(p.features);
      benchmark::DoNotOptimize(c.probabilities.data());
    }
  }
}
BENCHMARK(BM_ClassifyRawTrialThreeTasks)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace motion
