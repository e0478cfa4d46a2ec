// Speed of the reference networks (spec/architectures.md) on the engine.
// bench/compare.py runs this next to bench/pytorch_reference.py and prints
// the ratio; see docs/benchmarks.md for the measured numbers.
//
//   build/release/bench/motion_bench --benchmark_filter=Generator
//
// Arguments: {batch, threads}.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "core/autograd/engine.h"
#include "core/autograd/grad_mode.h"
#include "core/models/classifier.h"
#include "core/models/critic.h"
#include "core/models/critic_passes.h"
#include "core/models/generator.h"
#include "core/ops/elementwise.h"
#include "core/ops/gemm.h"
#include "core/ops/reduction.h"
#include "core/optim/optimizer.h"
#include "core/parallel/thread_pool.h"
#include "core/tensor/storage.h"

namespace motion {
namespace {

TensorF normal_tensor(const Shape& shape, Rng& rng) {
  TensorF t = TensorF::empty(shape);
  std::normal_distribution<float> normal(0.f, 1.f);
  for (int64_t i = 0; i < t.numel(); ++i) t.data()[i] = normal(rng);
  return t;
}

TensorF one_hot_conditions(int64_t batch, Rng& rng) {
  TensorF y = TensorF::zeros({batch, 5});
  for (int64_t b = 0; b < batch; ++b) {
    y.data()[b * 5 + static_cast<int64_t>(rng() % 3)] = 1.f;
    y.data()[b * 5 + 3 + static_cast<int64_t>(rng() % 2)] = 1.f;
  }
  return y;
}

void set_threads(const benchmark::State& state) { set_num_threads(static_cast<int>(state.range(1))); }

// The GEMM work of one iteration, in GFLOP (counted by core/ops/gemm.cpp
// since `flops_before`): with the wall time, how near the case runs to the
// machine's GEMM speed.
void report_gemm_work(benchmark::State& state, int64_t flops_before) {
  const double per_iteration = static_cast<double>(gemm_flops_counted() - flops_before) /
                               static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  state.counters["gemm_gflop"] = per_iteration / 1e9;
}

// After the timed loop, `runs` more iterations of `body` with the GEMM timing
// on (core/ops/gemm.h): the share of their wall time during which a GEMM ran
// (gemm_share) and the GEMM calls per iteration (gemm_calls). The timed loop
// itself runs with the timing off.
template <typename Body>
void report_gemm_share(benchmark::State& state, Body&& body, int runs = 5) {
  set_gemm_timing(true);
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < runs; ++i) body();
  const double wall_ns = static_cast<double>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count());
  const GemmTiming timing = gemm_timing();
  set_gemm_timing(false);
  state.counters["gemm_share"] = static_cast<double>(timing.busy_ns) / std::max(1.0, wall_ns);
  state.counters["gemm_calls"] = static_cast<double>(timing.calls) / runs;
}

void BM_GeneratorForward(benchmark::State& state) {
  set_threads(state);
  const int64_t batch = state.range(0);
  Rng rng(1);
  Generator<float> generator({100, 5, false}, rng);
  const TensorF z = normal_tensor({batch, 100}, rng);
  const TensorF y = one_hot_conditions(batch, rng);
  NoGradGuard no_grad;
  const auto pass = [&] {
    TensorF out = generator.forward(z, y);
    benchmark::DoNotOptimize(out.data());
  };
  const int64_t flops_before = gemm_flops_counted();
  for (auto _ : state) pass();
  state.SetItemsProcessed(state.iterations() * batch);
  report_gemm_work(state, flops_before);
  report_gemm_share(state, pass);
}

void BM_ClassifierForward(benchmark::State& state) {
  set_threads(state);
  const int64_t batch = state.range(0);
  Rng rng(1);
  Classifier<float> classifier(2, rng);
  classifier.set_training(false);
  const TensorF x = normal_tensor({batch, 32, 48}, rng);
  NoGradGuard no_grad;
  const int64_t flops_before = gemm_flops_counted();
  for (auto _ : state) {
    TensorF logits = classifier.forward(x);
    benchmark::DoNotOptimize(logits.data());
  }
  state.SetItemsProcessed(state.iterations() * batch);
  report_gemm_work(state, flops_before);
}

// One WGAN-GP critic update: D(real), D(fake), gradient penalty (double
// backward), backward into the critic, Adam step, as wgan_trainer runs it (the
// three passes concurrently). Fake motions come from the generator without a
// graph, as in training.
void BM_CriticStep(benchmark::State& state) {
  set_threads(state);
  keep_freed_memory_in_the_heap();  // as the trainers do
  const int64_t batch = state.range(0);
  Rng rng(1);
  Generator<float> generator({100, 5, false}, rng);
  Critic<float> critic({5, 32, 48, false}, rng);
  Adam<float> adam(critic.parameters(), {1e-4, 0.5, 0.9, 1e-8});
  const TensorF real = normal_tensor({batch, 32, 48}, rng);
  const TensorF y = one_hot_conditions(batch, rng);
  const TensorF z = normal_tensor({batch, 100}, rng);
  std::uniform_real_distribution<float> uniform(0.f, 1.f);
  const auto step = [&] {
    TensorF fake;
    {
      NoGradGuard no_grad;
      fake = generator.forward(z, y);
    }
    TensorF eps = TensorF::empty({batch, 1, 1});
    for (int64_t i = 0; i < batch; ++i) eps.data()[i] = uniform(rng);
    adam.zero_grad();
    const CriticPassResults<float> passes =
        run_critic_passes<float>(critic, {{real, y}, {fake, y}}, {real, fake, y, eps});
    const TensorF loss = add(sub(mean(passes.scores[1]), mean(passes.scores[0])), mul_scalar(passes.penalty, 10.f));
    backward(loss);
    adam.step();
  };
  const int64_t flops_before = gemm_flops_counted();
  for (auto _ : state) step();
  state.SetItemsProcessed(state.iterations() * batch);
  report_gemm_work(state, flops_before);
  report_gemm_share(state, step);
}

// One generator update: -mean(D(G(z))), backward into the generator only (not
// the critic's weights), Adam step.
void BM_GeneratorStep(benchmark::State& state) {
  set_threads(state);
  keep_freed_memory_in_the_heap();  // as the trainers do
  const int64_t batch = state.range(0);
  Rng rng(1);
  Generator<float> generator({100, 5, false}, rng);
  Critic<float> critic({5, 32, 48, false}, rng);
  Adam<float> adam(generator.parameters(), {1e-4, 0.5, 0.9, 1e-8});
  const TensorF y = one_hot_conditions(batch, rng);
  const auto step = [&] {
    const TensorF z = normal_tensor({batch, 100}, rng);
    adam.zero_grad();
    const TensorF loss = neg(mean(critic.forward(generator.forward(z, y), y)));
    backward_into(loss, generator.parameters());
    adam.step();
  };
  const int64_t flops_before = gemm_flops_counted();
  for (auto _ : state) step();
  state.SetItemsProcessed(state.iterations() * batch);
  report_gemm_work(state, flops_before);
  report_gemm_share(state, step);
}

// The machine's GEMM limit as the engine reaches it: one square float
// product (gemm() on OpenBLAS's kernels, split over the threads); the other
// cases' GEMM work divided by this rate is their floor.
void BM_GemmSquare(benchmark::State& state) {
  set_threads(state);
  const int64_t n = state.range(0);
  Rng rng(1);
  const TensorF a = normal_tensor({n, n}, rng), b = normal_tensor({n, n}, rng);
  TensorF c = TensorF::empty({n, n});
  const int64_t flops_before = gemm_flops_counted();
  for (auto _ : state) {
    gemm<float>(a.data(), n, n, false, b.data(), n, n, false, c.data(), false);
    benchmark::DoNotOptimize(c.data());
  }
  report_gemm_work(state, flops_before);
}

// The generator's three convolution products at batch 1 (weights 192 x 1920,
// 96 x 960, 48 x 480 against 8, 16 and 32 patch rows), one thread, on the
// narrow kernel (kernel:0) or gemm() (kernel:1): which one conv1d should
// take on this machine (core/ops/conv1d.cpp, kNarrowKernelPays).
void BM_Batch1ConvProduct(benchmark::State& state) {
  set_num_threads(1);
  constexpr int64_t kShapes[3][3] = {{192, 1920, 8}, {96, 960, 16}, {48, 480, 32}};
  const int64_t* shape = kShapes[state.range(0)];
  const int64_t m = shape[0], k = shape[1], n = shape[2];
  Rng rng(1);
  const TensorF weights = normal_tensor({m, k}, rng), patch_rows = normal_tensor({n, k}, rng);
  TensorF out = TensorF::empty({m, n});
  const int64_t flops_before = gemm_flops_counted();
  for (auto _ : state) {
    if (state.range(1) == 0) {
      gemm_nt_narrow<float>(weights.data(), m, k, patch_rows.data(), n, out.data());
    } else {
      gemm<float>(weights.data(), m, k, false, patch_rows.data(), n, k, true, out.data(), false);
    }
    benchmark::DoNotOptimize(out.data());
  }
  report_gemm_work(state, flops_before);
}

BENCHMARK(BM_Batch1ConvProduct)
    ->ArgNames({"shape", "kernel"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GemmSquare)->ArgNames({"size", "threads"})->ArgsProduct({{1024}, {1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeneratorForward)
    ->ArgNames({"batch", "threads"})
    ->ArgsProduct({{1, 2, 4, 8, 64}, {1, 2}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClassifierForward)
    ->ArgNames({"batch", "threads"})
    ->ArgsProduct({{1, 64}, {1, 2}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CriticStep)->ArgNames({"batch", "threads"})->ArgsProduct({{64}, {1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeneratorStep)->ArgNames({"batch", "threads"})->ArgsProduct({{64}, {1, 2}})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace motion

BENCHMARK_MAIN();
