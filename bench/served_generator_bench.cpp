// The generator's forward pass as motiond runs it: on one thread (a request
// worker inside a SerialRegion), per batch size, with the engine's default
// GEMM (kernel:0: OpenBLAS, or in an AVX-512 build the batch-invariant one
// itself) and inside a BatchInvariantGemm as every served request runs
// (kernel:1, gemm_invariant.h). Items are motions, so items/s compares
// batch sizes directly. docs/benchmarks.md ("Dynamic batching") has the numbers.
//
//   build/release/bench/motion_bench --benchmark_filter='ServedGeneratorForward'
#include <benchmark/benchmark.h>

#include <optional>
#include <random>

#include "core/autograd/grad_mode.h"
#include "core/models/generator.h"
#include "core/ops/gemm_invariant.h"
#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

void BM_ServedGeneratorForward(benchmark::State& state) {
  const int64_t batch = state.range(0);
  const bool invariant = state.range(1) != 0;
  Rng rng(1);
  Generator<float> generator({100, 5, false}, rng);
  TensorF z = TensorF::empty({batch, 100});
  std::normal_distribution<float> normal(0.F, 1.F);
  for (int64_t i = 0; i < z.numel(); ++i) z.data()[i] = normal(rng);
  TensorF y = TensorF::zeros({batch, 5});
  for (int64_t b = 0; b < batch; ++b) y.data()[b * 5 + b % 3] = y.data()[b * 5 + 3 + b % 2] = 1.F;
  NoGradGuard no_grad;
  const SerialRegion serial;
  for (auto _ : state) {
    std::optional<BatchInvariantGemm> scope;
    if (invariant) scope.emplace();
    TensorF out = generator.forward(z, y);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * batch);
}
BENCHMARK(BM_ServedGeneratorForward)
    ->ArgNames({"batch", "kernel"})
    ->ArgsProduct({{1, 2, 4, 8, 16, 32, 64}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace motion
